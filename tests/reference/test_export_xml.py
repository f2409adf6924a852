"""export_xml: the XML scene loads in plain Mitsuba and renders the reference image."""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from pathlib import Path

import mitsuba as mi
import numpy as np
import pytest
from conftest import make_scene

from reference.export_xml import export_xml
from reference.integrator import register
from reference.render import render_reference
from tracer.scene import (
    FiniteCylinder,
    InfiniteCylinder,
    Material,
    Mesh,
    Plane,
    PointLight,
    Sphere,
    Triangle,
)

# The same samples through the same geometry: only float32 rounding may differ.
ROUND_TRIP_ATOL = 1e-5

MATERIALS = {
    "m": Material("m", (0.8, 0.5, 0.3)),
    "g": Material("g", (0.5, 0.5, 0.5), two_sided=True),
    "mirror": Material("mirror", (0.2, 0.2, 0.2), reflectivity=0.5, mirror_color=(1, 0.8, 0.6)),
}
LIGHT = (PointLight((2.0, 3.0, -4.0), (1.0, 0.9, 0.8), 30.0),)


def _objects(material="m"):
    quad = Mesh(
        Path("quad.ply"),
        np.array([[1.0, -1.0, -2.0], [2.0, -1.0, -2.0], [1.5, 0.0, -2.0]]),
        np.array([[0, 2, 1]], dtype=np.int32),
        "g",
    )
    return [
        Sphere((0.0, 0.0, 0.0), 0.8, material),
        Plane((0.0, 1.0, 0.0), 1.0, "g"),
        FiniteCylinder((-1.6, -1.0, 0.5), (-1.6, 0.2, 0.5), 0.3, True, "m"),
        InfiniteCylinder("x", (0.0, 0.0, 3.0), 0.3, "g"),
        Triangle(((-1.0, 0.5, -1.5), (0.0, 1.3, -1.5), (1.0, 0.5, -1.5)), "m"),
        quad,
    ]


def _load_and_render(path: Path) -> np.ndarray:
    return np.array(mi.render(mi.load_file(str(path), optimize=False)))[..., :3]


def test_round_trip_without_reflection_uses_stock_path(tmp_path, variant):
    scene = make_scene(_objects(), LIGHT, MATERIALS, spp=16)
    path = export_xml(scene, tmp_path / "scene.xml")
    root = ET.parse(path).getroot()
    assert root.get("version").startswith("3.")
    assert root.find("integrator").get("type") == "path"
    assert sorted(p.name for p in tmp_path.glob("*.ply")) == [
        "scene_obj001_plane.ply",
        "scene_obj005_mesh.ply",
        "scene_triangles000.ply",
    ]
    image = _load_and_render(path)
    np.testing.assert_allclose(image, render_reference(scene).image, atol=ROUND_TRIP_ATOL)


def test_the_whitted_option_renders_the_reference_image_without_masks(tmp_path, variant):
    scene = make_scene(_objects("mirror"), LIGHT, MATERIALS, spp=4, background=(0.1, 0.2, 0.3))
    path = export_xml(scene, tmp_path / "scene.xml", integrator="whitted_ref")
    integrator = ET.parse(path).getroot().find("integrator")
    assert integrator.get("type") == "whitted_ref"
    assert integrator.find("boolean[@name='masks']").get("value") == "false"
    assert "register()" in path.read_text()
    register()
    mine = render_reference(scene)
    image = np.array(mi.render(mi.load_file(str(path), optimize=False)))
    assert image.shape[-1] == 3  # RGB only: write_bitmap and the mitsuba command take it
    np.testing.assert_allclose(image, mine.image, atol=ROUND_TRIP_ATOL)
    assert mine.reflected.any()
    # Without masks no shape needs a kind: Mitsuba's default (merging) load renders too.
    merged = mi.load_file(str(path))
    assert np.array(mi.render(merged)).shape == image.shape


def test_default_load_merges_meshes_and_the_integrator_says_so(tmp_path, variant):
    """Mitsuba's default load merges meshes sharing a BSDF into one shape with an
    empty id; whitted_ref with its masks refuses it and names the fix (optimize=False)."""
    mats = dict(MATERIALS, mirror=Material("mirror", (0.2, 0.2, 0.2), reflectivity=0.5))
    triangle = Triangle(((-1.0, 0.5, -1.5), (0.0, 1.3, -1.5), (1.0, 0.5, -1.5)), "mirror")
    objects = [Plane((0.0, 1.0, 0.0), 1.0, "mirror"), triangle]
    scene = make_scene(objects, LIGHT, mats, spp=1)
    path = export_xml(scene, tmp_path / "scene.xml", integrator="whitted_ref")
    masked = path.read_text().replace('name="masks" value="false"', 'name="masks" value="true"')
    path.write_text(masked)  # as a user asking for the masks would edit it
    register()
    merged = mi.load_file(str(path))
    assert "" in [s.id() for s in merged.shapes()]
    with pytest.raises(ValueError, match="optimize=False"):
        merged.integrator()._prepare(merged)  # what mi.render(merged) runs first
    assert "" not in [s.id() for s in mi.load_file(str(path), optimize=False).shapes()]


TINY_MESH_SCENE = """
[scene]
title = "t"
features = ["mesh"]
[camera]
position = [0, 0, -5]
look_at = [0, 0, 0]
fov = 40
width = 8
height = 6
[render]
spp = 4
[materials.m]
color = [0.5, 0.5, 0.5]
[[lights]]
position = [0, 0, -5]
intensity = 10.0
[[objects]]
type = "mesh"
file = "MESH"
material = "m"
"""


def _mesh_scene(folder: Path, mesh_name: str) -> tuple[Path, Path]:
    from harness.meshgen import write_mesh

    mesh = write_mesh(folder / mesh_name, np.eye(3), np.array([[0, 1, 2]], dtype=np.int32))
    scene = folder / "x.toml"
    scene.write_text(TINY_MESH_SCENE.replace("MESH", mesh_name))
    return scene, mesh


def test_export_never_overwrites_a_mesh_input_with_its_ply(tmp_path, variant, capsys):
    from harness.cli import main

    scene, mesh = _mesh_scene(tmp_path, "x_obj000_mesh.ply")  # the name the PLY would get
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    assert main(["export", str(scene), "-o", str(tmp_path / "x.xml")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"{mesh}: is an input of this run" in err
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before


def test_exported_files_follow_the_umask(tmp_path, variant):
    from harness.cli import main

    scene, _ = _mesh_scene(tmp_path, "m.ply")
    old = os.umask(0o022)
    try:
        assert main(["export", str(scene), "-o", str(tmp_path / "out" / "x.xml")]) == 0
    finally:
        os.umask(old)
    modes = {p.name: p.stat().st_mode & 0o777 for p in (tmp_path / "out").iterdir()}
    assert modes == {"x.xml": 0o644, "x_obj000_mesh.ply": 0o644, ".tracer-manifest.json": 0o644}
