"""A mesh lying behind each of its facets cannot shadow itself: its shadow rays skip it."""

from pathlib import Path

import numpy as np
import pytest

import tracer
from tracer import convexity, plan
from tracer.convexity import lies_behind_its_facets

SCENES = Path(__file__).parents[2] / "scenes"


def _mesh(name: str):
    (obj,) = [o for o in tracer.load_scene(SCENES / name).objects if o.kind == "mesh"]
    return obj.vertices, obj.faces


def test_a_convex_mesh_wound_outwards_lies_behind_its_facets():
    vertices, faces = _mesh("mesh-icosphere.toml")
    assert lies_behind_its_facets(vertices, faces)
    # Wound inwards, every other vertex is in front of each facet.
    assert not lies_behind_its_facets(vertices, faces[:, ::-1])


def test_a_torus_a_terrain_and_a_degenerate_face_do_not():
    assert not lies_behind_its_facets(*_mesh("mesh-torus.toml"))
    assert not lies_behind_its_facets(*_mesh("mesh-terrain.toml"))
    flat = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [2, 0, 0]], float)
    assert lies_behind_its_facets(flat, np.array([[0, 1, 2], [1, 0, 2]]))  # flat, both windings
    assert not lies_behind_its_facets(
        flat, np.array([[0, 1, 2], [0, 1, 3]])
    )  # collinear: no normal


def test_the_remembered_answer_follows_the_arrays_not_the_objects():
    vertices, faces = _mesh("mesh-icosphere.toml")
    vertices = vertices.copy()
    assert lies_behind_its_facets(vertices, faces)
    assert lies_behind_its_facets(vertices, faces)  # remembered
    vertices[0] *= 0.5  # dented in place: the same array object, another mesh
    assert not lies_behind_its_facets(vertices, faces)
    vertices[0] *= 2.0
    assert lies_behind_its_facets(vertices, faces)


def test_a_mesh_too_large_to_check_is_not_assumed_convex(monkeypatch):
    vertices, faces = _mesh("mesh-icosphere.toml")
    monkeypatch.setattr(convexity, "BEHIND_CHECK_LIMIT", len(faces) * len(vertices) - 1)
    assert not lies_behind_its_facets(vertices, faces)


@pytest.mark.parametrize("name", ["mesh-icosphere.toml", "bench/mirrors-and-mesh.toml"])
def test_skipping_a_convex_mesh_in_its_own_shadow_rays_changes_no_byte(name):
    scene = tracer.load_scene(SCENES / name)
    assert tracer.make_plan(scene).mesh_behind_facets
    text = "\n".join(tracer.explain(tracer.make_plan(scene), False, "robust", None))
    assert "shadow rays leaving it skip its BVH" in text
    for kwargs in ({"spp": 4}, {"spp": 16, "adaptive": True}):
        fast = tracer.render(scene, **kwargs)
        full = tracer.render(scene, specialise=False, **kwargs)
        assert fast.image.tobytes() == full.image.tobytes()
        assert np.array_equal(fast.shadowed, full.shadowed) and fast.rays == full.rays


def test_the_skip_reaches_the_core_and_would_show_if_the_mesh_could_shadow_itself(monkeypatch):
    # Planted fault: call the torus convex. Its inner ring then loses its own shadows,
    # which is what the byte equality above would catch on a wrongly judged mesh.
    scene = tracer.load_scene(SCENES / "mesh-torus.toml")
    assert not tracer.make_plan(scene).mesh_behind_facets
    honest = tracer.render(scene, spp=1)
    monkeypatch.setattr(plan, "lies_behind_its_facets", lambda vertices, faces: True)
    assert tracer.make_plan(scene).mesh_behind_facets
    wrong = tracer.render(scene, spp=1)
    assert wrong.image.tobytes() != honest.image.tobytes()
    assert (wrong.shadowed != 0).sum() < (honest.shadowed != 0).sum()
