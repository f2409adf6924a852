"""Plane intersection: A x + B y + C z + D = 0 with a non-unit normal."""

import numpy as np
import pytest

import tracer

from .conftest import one_object


def plane(normal, d):
    return one_object("plane", f"normal = {[float(c) for c in normal]}\nd = {d}")


def test_t_and_normal_match_the_closed_form():
    n = np.array([0.5, 2.0, -1.0])
    d = 1.5
    rng = np.random.default_rng(1)
    o = rng.uniform(-5, 5, (500, 3))
    dirs = rng.normal(size=(500, 3))
    hits = tracer.intersect(plane(n, d), o, dirs)
    t = -(o @ n + d) / (dirs @ n)
    expect_hit = t > 0
    assert (hits.prim[expect_hit] == 0).all()
    assert (hits.prim[~expect_hit] == -1).all()
    np.testing.assert_allclose(hits.t[expect_hit], t[expect_hit], rtol=1e-12)
    np.testing.assert_allclose(
        hits.normal[expect_hit], np.tile(n / np.linalg.norm(n), (expect_hit.sum(), 1))
    )


def test_d_offsets_the_plane():
    # normal [0, 1, 0] with d = -2 is the plane y = 2.
    hits = tracer.intersect(plane([0, 1, 0], -2.0), [[0.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    assert hits.t[0] == pytest.approx(2.0)


@pytest.mark.parametrize("origin", [[0.0, 1.0, 0.0], [0.0, 0.0, 0.0]])
def test_parallel_rays_miss_without_nan(origin):
    hits = tracer.intersect(plane([0, 1, 0], 0.0), [origin], [[1.0, 0.0, 0.0]])
    assert hits.prim[0] == -1 and np.isinf(hits.t[0]) and not np.isnan(hits.normal).any()


def test_grazing_ray_still_hits_far_away():
    hits = tracer.intersect(plane([0, 1, 0], 0.0), [[0.0, 1.0, 0.0]], [[1.0, -1e-6, 0.0]])
    assert hits.t[0] == pytest.approx(1e6, rel=1e-9)
