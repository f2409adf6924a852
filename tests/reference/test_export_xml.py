"""export_xml: the XML scene loads in plain Mitsuba and renders the reference image."""

from __future__ import annotations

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


def test_round_trip_with_reflection_uses_the_whitted_plugin(tmp_path, variant):
    scene = make_scene(_objects("mirror"), LIGHT, MATERIALS, spp=4, background=(0.1, 0.2, 0.3))
    path = export_xml(scene, tmp_path / "scene.xml")
    assert ET.parse(path).getroot().find("integrator").get("type") == "whitted_ref"
    assert "Python" in path.read_text()
    register()
    mine = render_reference(scene)
    image = _load_and_render(path)
    np.testing.assert_allclose(image, mine.image, atol=ROUND_TRIP_ATOL)
    assert mine.reflected.any()


def test_default_load_merges_meshes_and_the_integrator_says_so(tmp_path, variant):
    """Mitsuba's default load merges meshes sharing a BSDF into one shape with an
    empty id; whitted_ref refuses it and names the fix (optimize=False)."""
    mats = dict(MATERIALS, mirror=Material("mirror", (0.2, 0.2, 0.2), reflectivity=0.5))
    triangle = Triangle(((-1.0, 0.5, -1.5), (0.0, 1.3, -1.5), (1.0, 0.5, -1.5)), "mirror")
    objects = [Plane((0.0, 1.0, 0.0), 1.0, "mirror"), triangle]
    path = export_xml(make_scene(objects, LIGHT, mats, spp=1), tmp_path / "scene.xml")
    register()
    merged = mi.load_file(str(path))
    assert "" in [s.id() for s in merged.shapes()]
    with pytest.raises(ValueError, match="optimize=False"):
        merged.integrator()._prepare(merged)  # what mi.render(merged) runs first
    assert "" not in [s.id() for s in mi.load_file(str(path), optimize=False).shapes()]
