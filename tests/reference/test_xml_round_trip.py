"""Export then import gives back an equal scene, over generated scenes (every feature)."""

from __future__ import annotations

import numpy as np
import pytest

import tracer
from harness.scenegen import generate
from reference.export_xml import export_xml

# Generated scenes checked: with seed 22 they hold every primitive kind, meshes included.
ROUND_TRIP_SCENES = 12


def assert_equal_scenes(a: tracer.Scene, b: tracer.Scene) -> None:
    assert (a.info, a.camera, a.render, a.gate) == (b.info, b.camera, b.render, b.gate)
    assert a.materials == b.materials and a.lights == b.lights
    assert len(a.objects) == len(b.objects)
    for x, y in zip(a.objects, b.objects, strict=True):
        if x.kind == "mesh":
            assert x.material == y.material
            assert np.array_equal(x.vertices, y.vertices) and np.array_equal(x.faces, y.faces)
        else:
            assert x == y


@pytest.fixture(scope="module")
def generated(tmp_path_factory):
    out = tmp_path_factory.mktemp("gen") / "scenes"
    return [
        tracer.load_scene(p)
        for p in generate(seed=22, count=ROUND_TRIP_SCENES, profile="small", out=out)
    ]


def test_generated_scenes_cover_every_kind(generated):
    kinds = {o.kind for s in generated for o in s.objects}
    assert kinds == set(tracer.PRIMITIVE_KINDS)


def test_export_then_import_gives_an_equal_scene(generated, tmp_path):
    for i, scene in enumerate(generated):
        path = export_xml(scene, tmp_path / f"s{i}.xml")
        assert_equal_scenes(tracer.load_scene(path), scene)


def test_an_edited_export_is_read_from_its_body(generated, tmp_path):
    scene = next(s for s in generated if s.info.title and not s.mesh_files)
    path = export_xml(scene, tmp_path / "e.xml")
    path.write_bytes(path.read_bytes().replace(b"<scene", b"<!-- edited -->\n<scene", 1))
    with pytest.warns(UserWarning, match="edited after tracer export"):
        try:
            tracer.load_scene(path)
        except tracer.SceneError as err:  # a body naming the project's integrator: refused
            assert "line" in str(err)
