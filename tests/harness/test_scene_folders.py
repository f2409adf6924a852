"""A folder given to `validate` or `conform` stands for its TOML and XML scenes (issue 22)."""

from __future__ import annotations

import shutil
import subprocess
import sys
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


def test_an_xml_scene_mitsuba_refuses_is_bad_input_before_any_render(tmp_path, capsys):
    """Our reader takes what it maps (a gaussian filter's unknown property is not its
    business); Mitsuba refuses the file. That is the user's file: exit 2, one line
    naming it, nothing rendered or written (not an ERROR row and exit 3)."""
    text = (XML / "sphere-floor.xml").read_text()
    assert '<rfilter type="box"/>' in text
    bad = tmp_path / "bad.xml"
    bad.write_text(
        text.replace(
            '<rfilter type="box"/>',
            '<rfilter type="gaussian"><float name="bogus" value="2"/></rfilter>',
        )
    )
    report = tmp_path / "report"
    assert main(["conform", str(bad), "--report", str(report)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith(f"tracer: error: {bad}: Mitsuba cannot read it: ")
    assert 'unreferenced property in rfilter plugin of type "gaussian"' in err[-1]
    assert not report.exists()


def test_a_warning_is_one_line_on_the_command_line(tmp_path):
    text = (XML / "sphere-floor.xml").read_text()
    (tmp_path / "g.xml").write_text(text.replace('"box"', '"gaussian"'))
    done = subprocess.run(
        [sys.executable, "-m", "harness.cli", "validate", str(tmp_path / "g.xml")],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0
    assert done.stderr.splitlines() == [
        f"tracer: warning: {tmp_path / 'g.xml'}: line 24: rfilter 'gaussian': the model"
        " box-filters each pixel; Mitsuba's filter weighs samples across neighbouring pixels"
        " (a slightly blurred image)"
    ]


def test_render_with_mitsuba_refuses_a_file_mitsuba_cannot_read(tmp_path, capsys):
    text = (XML / "sphere-floor.xml").read_text()
    bad = tmp_path / "bad.xml"
    bad.write_text(
        text.replace(
            '<rfilter type="box"/>',
            '<rfilter type="gaussian"><float name="bogus" value="2"/></rfilter>',
        )
    )
    out = tmp_path / "out.exr"
    assert main(["render", str(bad), "-o", str(out), "--renderer", "mitsuba"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith(f"tracer: error: {bad}: Mitsuba cannot read it: ")
    assert not out.exists() and sorted(p.name for p in tmp_path.iterdir()) == ["bad.xml"]


def test_a_reader_that_leaves_early_ends_the_command_quietly(tmp_path):
    import numpy as np

    for name in ("a.npy", "b.npy"):
        np.save(tmp_path / name, np.random.default_rng(len(name)).random((24, 32, 3), np.float32))
    command = [sys.executable, "-m", "harness.cli", "compare", "a.npy", "b.npy"]
    with subprocess.Popen(
        command, cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE
    ) as p:
        p.stdout.close()  # as `| true` does: nobody reads what compare prints
        err = p.stderr.read().decode()
    assert p.returncode == 141, err
    assert err == ""
