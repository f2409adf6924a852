"""The renderer against its specification: trace_path (tracer/src/trace_path.cpp) states
the model one camera ray at a time, with no lanes, grids, blocker caches or skipped
shadow rays; the integrator must give its bytes on every suite scene and numerics mode."""

from __future__ import annotations

import pytest

import tracer
from harness.digests.digest import pixels_differing
from harness.digests.grid import REDUCED_SIDE, REPO, reduced, suite_scenes

SUITE = suite_scenes()
SCENES = REPO / "scenes"


@pytest.mark.parametrize("path", SUITE, ids=lambda p: p.name)
def test_the_integrator_gives_the_bytes_of_the_models_statement(path):
    scene = reduced(tracer.load_scene(path), REDUCED_SIDE)
    for numerics in tracer.NUMERICS:
        for spp in (1, 9):
            lanes = tracer.render(scene, spp=spp, numerics=numerics)
            spec = tracer.render(scene, spp=spp, numerics=numerics, integrator="path")
            names, pixels = pixels_differing(lanes, spec)
            assert not names, f"{numerics}, {spp} spp: {names} differ in {pixels} pixels"


@pytest.mark.parametrize("name", ["sphere-one-light", "tutorial-showcase"])
def test_the_statement_traces_every_shadow_ray_the_lanes_may_skip(name):
    # A lone convex object cannot shadow itself (no shadow rays: tracer.plan), and
    # past the first hit a surface showing no direct light hides its shadows.
    scene = reduced(tracer.load_scene(SCENES / f"{name}.toml"), REDUCED_SIDE)
    lanes = tracer.render(scene, spp=1)
    spec = tracer.render(scene, spp=1, integrator="path")
    assert spec.rays > lanes.rays


def test_the_statement_refuses_what_it_does_not_state():
    scene = tracer.load_scene(SCENES / "sphere-one-light.toml")
    with pytest.raises(ValueError, match="integrator 'path' renders without adaptive"):
        tracer.render(scene, spp=1, integrator="path", adaptive=True)
    with pytest.raises(ValueError, match="integrator must be one of lanes, path"):
        tracer.render(scene, spp=1, integrator="spec")
