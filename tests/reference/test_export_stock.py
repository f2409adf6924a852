"""An exported file renders to a plain RGB image in stock Mitsuba (issue 22): the
`mitsuba` command and ``mi.util.write_bitmap`` take it, and where stock `path` is not
the model the file and the terminal say what differs."""

from __future__ import annotations

import shutil
import subprocess
import xml.etree.ElementTree as ET

import mitsuba as mi
import numpy as np
import pytest

from harness.cli import main

# A mirror-blend sphere over a plane, the shape of scenes/blend.toml, tiny.
BLEND = """
[scene]
title = "blend"
features = ["sphere", "plane", "reflection", "blend"]
[camera]
position = [0, 1, -5]
look_at = [0, 0.5, 0]
fov = 40
width = 16
height = 12
[render]
spp = 1
EXTRA
[materials.half]
color = [0.8, 0.3, 0.2]
reflectivity = 0.5
[materials.floor]
color = [0.6, 0.6, 0.6]
[[lights]]
position = [2, 4, -3]
intensity = 40.0
[[objects]]
type = "sphere"
center = [0, 0.8, 0]
radius = 0.8
material = "half"
[[objects]]
type = "plane"
normal = [0, 1, 0]
d = 0.0
material = "floor"
"""
# Seconds the stock command may take on a 16 x 12 image at 1 spp (it takes about 2).
MITSUBA_COMMAND_TIMEOUT = 120


def _export(tmp_path, capsys, extra: str = "", *options: str):
    toml = tmp_path / "blend.toml"
    toml.write_text(BLEND.replace("EXTRA", extra))
    xml = tmp_path / "blend.xml"
    assert main(["export", str(toml), "-o", str(xml), *options]) == 0
    return xml, capsys.readouterr().err


@pytest.mark.skipif(shutil.which("mitsuba") is None, reason="no mitsuba command")
def test_the_stock_mitsuba_command_renders_an_exported_mirror_scene(tmp_path, capsys):
    xml, _ = _export(tmp_path, capsys)
    assert ET.parse(xml).getroot().find("integrator").get("type") == "path"
    out = tmp_path / "out.exr"
    run = subprocess.run(
        ["mitsuba", "-m", "scalar_rgb", str(xml), "-o", str(out)],
        capture_output=True,
        text=True,
        timeout=MITSUBA_COMMAND_TIMEOUT,
    )
    assert run.returncode == 0, run.stdout + run.stderr
    bitmap = mi.Bitmap(str(out))
    assert bitmap.channel_count() == 3 and list(bitmap.size()) == [16, 12]


def test_load_render_and_write_bitmap_take_an_exported_file(tmp_path, capsys, variant):
    xml, _ = _export(tmp_path, capsys)
    image = mi.render(mi.load_file(str(xml)), spp=1)  # Mitsuba's default load
    assert image.shape == (12, 16, 3)
    mi.util.write_bitmap(str(tmp_path / "out.png"), image, write_async=False)
    assert (tmp_path / "out.png").stat().st_size > 0
    assert np.array(image).max() > 0


def test_where_stock_path_is_not_the_model_the_file_and_terminal_say_so(tmp_path, capsys):
    extra = 'falloff = "none"\nbackground = [0.1, 0.2, 0.3]'
    xml, err = _export(tmp_path, capsys, extra)
    lines = err.splitlines()
    assert len(lines) == 3 and all(line.startswith("tracer: warning: ") for line in lines)
    said = " ".join(lines)
    for words in ("diffuse interreflection", "falloff is 'none'", "background is (0.1, 0.2, 0.3)"):
        assert words in said
        assert words in xml.read_text()
    assert "NOT the model" in xml.read_text() and "--integrator whitted_ref" in said


def test_where_stock_path_is_the_model_nothing_is_said(tmp_path, capsys):
    toml = tmp_path / "matte.toml"
    toml.write_text(BLEND.replace("EXTRA", "").replace("reflectivity = 0.5", ""))
    assert main(["export", str(toml), "-o", str(tmp_path / "m.xml")]) == 0
    assert capsys.readouterr().err == ""
    root = ET.parse(tmp_path / "m.xml").getroot()
    assert root.find("integrator").find("integer[@name='max_depth']").get("value") == "2"
    assert "computes the model exactly" in (tmp_path / "m.xml").read_text()


def test_one_mirror_bounce_needs_no_warning(tmp_path, capsys):
    """max_depth 1 follows no mirror ray: stock path at depth 2 is the model again."""
    xml, err = _export(tmp_path, capsys, "max_depth = 1")
    assert err == "" and "computes the model exactly" in xml.read_text()


def test_the_whitted_option_writes_the_projects_integrator(tmp_path, capsys):
    xml, err = _export(tmp_path, capsys, "", "--integrator", "whitted_ref")
    assert err == ""
    assert ET.parse(xml).getroot().find("integrator").get("type") == "whitted_ref"
