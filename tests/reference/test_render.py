"""render_reference: orientation, passes, seeds and the shape of what it returns."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import make_scene

from reference import render as render_module
from reference.render import pass_seed, pass_spp, render_reference
from tracer.scene import KIND_CODE, Sphere

SPHERE = 1 << KIND_CODE["sphere"]


def _sphere_at(x, y):
    return make_scene([Sphere((x, y, 0.0), 0.6, "m")])


def _columns_and_rows(ref):
    rows, cols = np.nonzero(ref.kinds & SPHERE)
    return cols, rows


def test_plus_x_is_on_the_left(variant):
    cols, _ = _columns_and_rows(render_reference(_sphere_at(1.2, 0.0)))
    assert cols.size > 0 and cols.max() < 65 // 2


def test_plus_y_is_at_the_top(variant):
    _, rows = _columns_and_rows(render_reference(_sphere_at(0.0, 1.0)))
    assert rows.size > 0 and rows.max() < 49 // 2


def test_returns_typed_arrays_and_provenance(variant):
    ref = render_reference(_sphere_at(0.0, 0.0), spp=4)
    assert ref.image.shape == (49, 65, 3) and ref.image.dtype == np.float32
    assert ref.kinds.dtype == np.uint8 and ref.kinds.shape == (49, 65)
    assert ref.shadowed.dtype == np.uint32 and ref.reflected.dtype == bool
    assert ref.variant == variant and ref.spp == 4 and ref.passes == 1
    assert ref.mitsuba_version.startswith("3.") and ref.seconds > 0


def test_default_spp_is_the_scenes():
    scene = make_scene([Sphere((0.0, 0.0, 0.0), 0.6, "m")], spp=9)
    assert render_reference(scene).spp == 9


@pytest.mark.parametrize(
    ("spp", "pixels", "sampler", "expected"),
    [(64, 100, "stratified", 64), (1024, 100, "stratified", 256), (8, 100, "stratified", 4),
     (8, 100, "independent", 8), (256, 1 << 20, "stratified", 16)],
)  # fmt: skip
def test_pass_spp_divides_and_respects_limits(spp, pixels, sampler, expected):
    assert pass_spp(spp, pixels, sampler) == expected


def test_passes_average_to_the_full_count(variant, monkeypatch):
    scene = _sphere_at(0.0, 0.0)
    monkeypatch.setattr(render_module, "MAX_PASS_SPP", 4)
    split = render_reference(scene, spp=16)
    assert split.passes == 4 and split.spp == 16
    monkeypatch.setattr(render_module, "MAX_PASS_SPP", 256)
    whole = render_reference(scene, spp=16)
    assert whole.passes == 1
    # Different sample sets, the same estimate: edge pixels differ, the mean not.
    assert abs(split.image.mean() / whole.image.mean() - 1) < 1e-2
    assert np.array_equal(split.kinds, whole.kinds) or (split.kinds != whole.kinds).sum() < 10


def test_seed_changes_samples_but_is_deterministic(variant):
    scene = _sphere_at(0.0, 0.0)
    a, b, c = (render_reference(scene, spp=4, seed=s).image for s in (0, 0, 1))
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)
    assert pass_seed(5, 0) == 5 and pass_seed(5, 1) != pass_seed(6, 0)
