"""A folder given to `validate` or `conform` stands for its TOML and XML scenes (issue 22)."""

from __future__ import annotations

import shutil
from pathlib import Path

from harness.cli import main
from harness.conform import select_scenes

XML = Path(__file__).parents[1] / "tracer" / "xml"


def _folder(tmp_path: Path) -> Path:
    for name in ("sphere-floor.toml", "sphere-floor.xml", "docs-style-first.xml", "tetra.obj"):
        shutil.copy(XML / name, tmp_path / name)
    (tmp_path / "parts").mkdir()  # not a scene folder's scene: no recursion
    shutil.copy(XML / "parts" / "materials.xml", tmp_path / "parts" / "materials.xml")
    return tmp_path


def test_validate_takes_a_folders_toml_and_xml_scenes(tmp_path, capsys):
    folder = _folder(tmp_path)
    assert main(["validate", str(folder)]) == 0
    out = capsys.readouterr().out.splitlines()
    names = ["docs-style-first.xml", "sphere-floor.toml", "sphere-floor.xml"]
    assert out == [f"ok {folder / name}" for name in names]


def test_conform_selects_a_folders_xml_scenes_too(tmp_path):
    scenes = select_scenes([_folder(tmp_path)])
    assert [s.path.name for s in scenes] == [
        "docs-style-first.xml",
        "sphere-floor.toml",
        "sphere-floor.xml",
    ]


def test_parameters_go_to_a_folders_xml_scenes_only(tmp_path, capsys):
    """-D res=20 sizes the XML scenes that spell $res; the TOML beside them is untouched."""
    folder = _folder(tmp_path)
    (folder / "docs-style-first.xml").unlink()
    scenes = select_scenes([folder], parameters={"res": "20"})
    assert [(s.path.name, s.camera.width) for s in scenes] == [
        ("sphere-floor.toml", 64),
        ("sphere-floor.xml", 20),
    ]


def test_an_xml_scene_is_judged_on_the_shadows_it_shows(tmp_path):
    """XML declares no features: the importer names what its content shows, and the
    probe adds the mask-bearing words (shadow) so those pixels get a verdict of their own;
    a TOML scene keeps exactly what it declares."""
    scenes = {s.path.name: s for s in select_scenes([_folder(tmp_path)])}
    xml, toml = scenes["sphere-floor.xml"].info.features, scenes["sphere-floor.toml"].info.features
    assert "shadow" in xml and "shadow" not in toml
    assert xml[: len(toml)] == toml  # the importer's words first, as it named them
