"""A translated scene keeps its image under the oracle, and keeps apart in caches."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import tracer
from harness.oracle import render_oracle
from harness.translate import translated

SCENES = Path(__file__).resolve().parents[2] / "scenes"
OFFSET = 2000.0


# Every primitive kind between them: spheres, planes, both cylinders (capped), triangles, a mesh.
@pytest.mark.parametrize("name", ["shadows-every-kind", "tutorial-showcase", "mesh-mixed-winding"])
def test_the_oracle_sees_the_same_image_far_from_the_origin(name):
    scene = tracer.load_scene(SCENES / f"{name}.toml")
    near = render_oracle(scene, 32, 24, spp=4, seed=5)
    far = render_oracle(translated(scene, OFFSET), 32, 24, spp=4, seed=5)
    assert (near > 0).any()
    # Rounding of 2000-unit coordinates, 1e-13 relative, is all that may differ.
    np.testing.assert_allclose(far, near, rtol=1e-8, atol=1e-12)


def test_every_coordinate_moves_and_the_plane_follows():
    scene = tracer.load_scene(SCENES / "plane-abcd.toml")
    far = translated(scene, OFFSET)
    assert far.camera.position == tuple(c + OFFSET for c in scene.camera.position)
    assert far.lights[0].position == tuple(c + OFFSET for c in scene.lights[0].position)
    plane, moved = scene.objects[0], far.objects[0]
    # A point on the plane, moved, lies on the moved plane.
    n = np.asarray(plane.normal)
    x = -plane.d * n / n.dot(n)
    assert abs(n.dot(x + OFFSET) + moved.d) < 1e-9


def test_the_source_names_the_offset_and_zero_is_the_scene_itself():
    scene = tracer.load_scene(SCENES / "plane-abcd.toml")
    assert translated(scene, 0.0) is scene
    assert translated(scene, OFFSET).source != scene.source
