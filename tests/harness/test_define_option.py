"""`-D name=value` gives an XML scene's $name, as Mitsuba's own -D (issue 22)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from harness.cli import main
from harness.conform import select_scenes
from tests.harness.test_cli_inputs import one_error_line

XML = Path(__file__).parents[1] / "tracer" / "xml"
FIRST = XML / "docs-style-first.xml"  # $spp and $res, with <default>s of 16 and 48


def test_render_takes_parameters_over_the_files_defaults(tmp_path, capsys):
    out = tmp_path / "x.npy"
    assert main(["render", str(FIRST), "-o", str(out), "-D", "res=12", "-D", "spp=1"]) == 0
    assert np.load(out).shape == (12, 12, 3)
    assert main(["render", str(FIRST), "-o", str(out), "--spp", "1"]) == 0
    assert np.load(out).shape == (48, 48, 3)


@pytest.mark.parametrize(
    "define, words",
    [
        ("res", "-D: expected NAME=VALUE"),
        ("2x=3", "-D: expected NAME=VALUE"),
        ("unused=3", "parameters given but not used in the file: $unused"),
    ],
)
def test_bad_parameters_are_one_line_and_exit_2(capsys, define, words):
    assert main(["validate", str(FIRST), "-D", define]) == 2
    assert words in one_error_line(capsys)


def test_a_parameter_given_twice_is_refused(capsys):
    assert main(["validate", str(FIRST), "-D", "res=8", "-D", "res=9"]) == 2
    assert "-D: res is given twice" in one_error_line(capsys)


def test_a_toml_scene_takes_no_parameters(tmp_path, capsys):
    toml = XML / "sphere-floor.toml"
    assert main(["render", str(toml), "-o", str(tmp_path / "x.npy"), "-D", "res=8"]) == 2
    assert "apply only to Mitsuba XML scenes" in one_error_line(capsys)
    # validate and conform give -D to the XML scenes among theirs, as a folder's
    assert main(["validate", str(toml), str(FIRST), "-D", "res=8"]) == 0


def test_export_takes_parameters(tmp_path, capsys):
    out = tmp_path / "e.xml"
    assert main(["export", str(FIRST), "-o", str(out), "-D", "res=10"]) == 0
    assert '<integer name="width" value="10"' in out.read_text()


def test_over_several_files_each_xml_scene_takes_the_values_it_uses(capsys):
    # FIRST uses $res and $spp, REFS $spp only: neither is refused for the other's
    # name, and the values reach each (a folder's files are several files too).
    refs = XML / "docs-style-refs.xml"
    assert "$res" not in refs.read_text()
    assert main(["validate", str(FIRST), str(refs), "-D", "res=8", "-D", "spp=4"]) == 0
    assert capsys.readouterr().out.count("ok ") == 2
    # A value no file uses is still the mistake it is for one file.
    assert main(["validate", str(FIRST), str(refs), "-D", "res=8", "-D", "nothing=1"]) == 2
    assert "-D: $nothing: used by none of the scene files" in one_error_line(capsys)
    scenes = select_scenes([FIRST, refs], parameters={"res": "8", "spp": "4"})
    assert [dict(s.parameters) for s in scenes] == [{"res": "8", "spp": "4"}, {"spp": "4"}]
    assert scenes[0].camera.width == 8 and scenes[1].render.spp == 4
