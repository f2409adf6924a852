"""The triangles' BVH build is pinned: its shape (bvh_tree.h's shape_digest) is part of
what the tutorial's float tests see (a box clips a float hit its triangle's double box
would not hold) and of the speed, so a change to the build shows here and is approved
by updating SHAPES knowingly. The digest covers every node's float boxes, children,
counts and split axes, so it is the same on every machine for the same scene."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

import tracer
from tracer.core_scene import build_core_scene
from tracer.scene import Mesh

SCENES = Path(__file__).parents[2] / "scenes"
# scene -> (boxes in the tree, shape digest), from `tracer._core.stats` of the scene.
SHAPES = {
    "mesh-icosphere": (283, "aa47476f4516e38a"),
    "mesh-mixed-winding": (53, "e92e809891413f4d"),
    "mesh-terrain": (341, "b55776f246ea670a"),
    "mesh-torus": (465, "2985c38697d93d0e"),
    "two-sided": (3, "b8dd24b260aa622d"),
}


@pytest.mark.parametrize("name", sorted(SHAPES))
def test_the_bvh_of_each_mesh_scene_keeps_its_shape(name):
    stats = tracer._core.stats(build_core_scene(tracer.load_scene(SCENES / f"{name}.toml")))
    assert (stats["bvh_nodes"], f"{stats['bvh_shape']:016x}") == SHAPES[name]


def test_the_shape_digest_sees_a_moved_vertex():
    scene = tracer.load_scene(SCENES / "mesh-terrain.toml")
    i, mesh = next((i, o) for i, o in enumerate(scene.objects) if isinstance(o, Mesh))
    moved = mesh.vertices.copy()
    moved[7, 1] += 5.0  # out past every box it was in
    objects = list(scene.objects)
    objects[i] = dataclasses.replace(mesh, vertices=moved)
    other = dataclasses.replace(scene, objects=tuple(objects))
    a = tracer._core.stats(build_core_scene(scene))["bvh_shape"]
    assert a != tracer._core.stats(build_core_scene(other))["bvh_shape"]


def test_no_leaf_holds_more_than_four_triangles():
    # Five triangles stacked a thousandth apart: splitting them saves SAH nothing, so
    # only the leaf bound (BvhTree::kMaxLeafSize) keeps them out of one leaf.
    def stack(count: int) -> dict:
        objects = [
            {"type": "triangle", "material": "m",
             "vertices": [[1e-3 * i, 0, 0], [1 + 1e-3 * i, 0, 0], [1e-3 * i, 1, 0]]}
            for i in range(count)
        ]  # fmt: skip
        return {
            "scene": {"title": "stack", "features": ["triangle"]},
            "camera": {
                "position": [0.5, 0.5, -3],
                "look_at": [0.5, 0.5, 0],
                "fov": 40,
                "width": 8,
                "height": 8,
            },  # fmt: skip
            "materials": {"m": {"color": [0.5, 0.5, 0.5]}},
            "lights": [{"position": [0, 2, -3], "intensity": 10.0}],
            "objects": objects,
        }

    nodes = {n: tracer._core.stats(build_core_scene(tracer.load_dict(stack(n))))["bvh_nodes"]
             for n in (4, 5)}  # fmt: skip
    assert nodes == {4: 1, 5: 3}  # one leaf of four; a root and two leaves for five
