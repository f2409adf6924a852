"""The tracer gets every hard case right: zero failures where the truth is exact,
and within the case's named tolerance where it is precision-limited."""

from __future__ import annotations

import math

import numpy as np
import pytest

import tracer
from harness.hardcases import CASES, planes, reintersect, spheres
from harness.hardcases.record import EXACT, TRACER
from harness.hardcases.scenes import scene_of

from .conftest import case_id

# Cases the tracer fails today, with the diagnosis (issue 5). strict: once the
# C++ is fixed the test passes, xfail turns into a failure, and the entry goes.
# Cases the tracer is known to fail, each with its diagnosis (strict: a fix must
# remove its entry). Both earlier entries (collinear triangles, exactly parallel
# rays to a plane with a non-unit normal) are fixed in the core.
KNOWN_FAILURES: dict[str, str] = {}


@pytest.fixture(scope="module")
def by_index(records):
    return list(records.values())


@pytest.mark.parametrize("index", range(len(CASES)), ids=[case_id(c) for c in CASES])
def test_tracer_passes(by_index, index, request):
    record = by_index[index]
    if record.name in KNOWN_FAILURES:
        request.applymarker(pytest.mark.xfail(strict=True, reason=KNOWN_FAILURES[record.name]))
    figure = record.figures[TRACER]
    assert figure is not None and math.isfinite(figure), record.name
    assert figure <= record.tolerance, (
        f"{record.name}: {figure:g} {record.unit} > {record.tolerance:g} ({record.metric})"
    )


def test_exact_cases_have_zero_tolerance(records):
    """Only the cases with a stated precision limit carry a nonzero tolerance."""
    limited = {r.name for r in records.values() if r.tolerance != EXACT}
    expected = {"huge-sphere-2^20", "coplanar-floors"}
    expected |= {r.name for r in records.values() if r.name.startswith("plane-grazing-")}
    assert limited == expected


def test_huge_sphere_bound_is_what_the_cancellation_predicts(records):
    """~3 ulps of r^2 over c ~ 2 r h (h >= 0.5) bounds the t error; the figure is under it."""
    bound = 3 * 2.0**-53 * spheres.HUGE_RADIUS / (2 * 0.5)
    assert records["huge-sphere-2^20"].figures[TRACER] <= bound


def test_reintersect_camera_rays_all_hit(records):
    """The protocol's denominators: every camera ray of every instance hits in the tracer."""
    for shape in reintersect.SHAPES:
        record = records[f"reintersect-{shape}"]
        assert record.samples == reintersect.CONFIGS * reintersect.DIRECTIONS, shape


def test_no_ray_was_excluded_where_truth_is_exact(records):
    """The tangency bands and margins drop (almost) nothing: the figures cover the rays."""
    for r in records.values():
        assert r.excluded <= 0.01 * max(1, r.samples + r.excluded), r.name


def test_coplanar_floors_are_deterministic():
    """The same rays, in any order and repeated, get the same object and t."""
    gen = np.random.default_rng(0)
    o = np.stack([gen.uniform(-5, 5, 500), gen.uniform(0.5, 5, 500), gen.uniform(-5, 5, 500)], 1)
    d = np.tile([0.1, -1.0, 0.2], (500, 1))
    objects = [
        planes.Plane((0.0, 1.0, 0.0), 0.0, "matte"),
        planes.Plane((0.0, 3.0, 0.0), 0.0, "matte"),
        planes._floor_quad(1000.0),
    ]
    scene = scene_of(objects)
    first = tracer.intersect(scene, o, d)
    order = gen.permutation(500)
    again = tracer.intersect(scene, o[order], d[order])
    np.testing.assert_array_equal(again.prim, first.prim[order])
    np.testing.assert_array_equal(again.t, first.t[order])
