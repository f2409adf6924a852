"""Lines that print a user's path quote its control characters, as error lines do.

A file name holding a newline or an ANSI escape must neither split a `wrote`
line in two nor drive the terminal (`tracer.atomic.quote`).
"""

from __future__ import annotations

from pathlib import Path

from harness.cli import main
from harness.hardcases import __main__ as hardcases_main

from .test_cli_outputs import _hard_cases

SCENE = Path(__file__).parents[2] / "scenes" / "sphere-one-light.toml"
TINY = SCENE.read_text().replace("width = 161", "width = 8").replace("height = 121", "height = 6")
HOSTILE = "a\x1b[2J\nb"  # clears the screen, then breaks the line


def _printed_safely(out: str, lines: int) -> None:
    assert "\x1b" not in out and out.count("\n") == lines, repr(out)
    assert repr(HOSTILE)[1:-1] in out  # shown as its escapes


def test_render_quotes_the_scene_and_the_output(tmp_path, capsys):
    scene = tmp_path / f"{HOSTILE}.toml"
    scene.write_text(TINY)
    assert main(["render", str(scene), "-o", str(tmp_path / f"{HOSTILE}.npy")]) == 0
    _printed_safely(capsys.readouterr().out, 2)  # "rendering ..." and "wrote ..."


def test_hardcases_quotes_the_table_it_wrote(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(hardcases_main, "run_all", _hard_cases)
    assert hardcases_main.main(["--json", str(tmp_path / f"{HOSTILE}.json"), "--no-mitsuba"]) == 0
    wrote = [ln for ln in capsys.readouterr().out.splitlines(keepends=True) if "wrote" in ln]
    _printed_safely("".join(wrote), 1)
