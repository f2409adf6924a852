"""mitsuba_renders: which Mitsuba configurations `tracer bench` times at an spp: the
anchor's and, apart, the AOV integrator's."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import make_scene

from harness.bench import RUN_ORDER
from harness.bench_renderers import AOV_RENDERER
from reference import AnchorRender, ReferenceRender, mitsuba_renders
from tracer.scene import Material, Sphere

MATTE = make_scene([Sphere((0.0, 0.0, 0.0), 1.0, "m")], width=9, height=7)
MIRROR = make_scene(
    [Sphere((0.0, 0.0, 0.0), 1.0, "m")],
    materials={"m": Material("m", (0.8, 0.8, 0.8), reflectivity=1.0)},
)


def test_stratified_samplers_only_at_a_square_and_the_stock_path_without_reflection(variant):
    assert list(mitsuba_renders(MATTE, 2)) == ["mitsuba-independent", "mitsuba-path"]
    every = list(mitsuba_renders(MATTE, 4))
    assert every == [n for n in RUN_ORDER if n.startswith("mitsuba-")]  # the record's order
    assert "mitsuba-path" not in mitsuba_renders(MIRROR, 4)
    assert AOV_RENDERER in every and AOV_RENDERER not in mitsuba_renders(MATTE, 2)


def test_the_samplers_render_the_anchor_and_the_aov_name_the_conformance_integrator(variant):
    if variant != "llvm_ad_rgb":
        pytest.skip("the anchor is the llvm variant")
    renders = mitsuba_renders(MATTE, 1)
    assert isinstance(renders["mitsuba-stratified"](), AnchorRender)
    assert isinstance(renders[AOV_RENDERER](), ReferenceRender)


def test_each_configuration_renders_the_scene_in_rgb(variant):
    for name, render in mitsuba_renders(MATTE, 1).items():
        result = render()
        image = result if isinstance(result, np.ndarray) else result.image
        assert image.shape == (7, 9, 3), name
        assert image.max() > 0.0, name  # the lit sphere, seen by every configuration
