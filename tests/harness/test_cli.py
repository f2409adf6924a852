"""The command line end to end: exit status, one-line errors, nothing half-written."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from harness.cli import main

SCENES = Path(__file__).parents[2] / "scenes"
SCENE = SCENES / "sphere-one-light.toml"


def test_render_writes_the_image(tmp_path, capsys):
    out = tmp_path / "a.npy"
    assert main(["render", str(SCENE), "-o", str(out), "--spp", "4"]) == 0
    image = np.load(out)
    assert image.shape == (121, 161, 3) and image.dtype == np.float32 and image.max() > 0
    assert "wrote" in capsys.readouterr().out


def test_bad_scene_exits_2_with_one_line_and_writes_nothing(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text(SCENE.read_text().replace("radius = 1.0", "radius = -1.0"))
    out = tmp_path / "out.png"
    out.write_bytes(b"keep me")
    assert main(["render", str(bad), "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0
    assert f"{bad}: objects[0].radius:" in err
    assert out.read_bytes() == b"keep me"


@pytest.mark.parametrize(
    "args",
    [
        ["render", str(SCENE), "-o", "x.jpg"],
        ["render", str(SCENE), "-o", "x.png", "--spp", "3"],
        ["render", str(SCENE), "-o", "x.png", "--threads", "0"],
        ["render", str(SCENE)],
        ["frobnicate"],
    ],
)
def test_usage_errors_exit_2(args, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert exit_status(args) == 2
    assert list(tmp_path.iterdir()) == []
    assert capsys.readouterr().err.strip().count("\n") == 0


def exit_status(args: list[str]) -> int:
    """main's return value, or the status argparse exits with."""
    try:
        return main(args)
    except SystemExit as exit_:
        return int(exit_.code)


def test_validate_checks_every_scene(capsys):
    scenes = sorted(str(p) for p in SCENES.glob("*.toml"))
    assert main(["validate", *scenes]) == 0
    assert capsys.readouterr().out.count("ok ") == len(scenes)


def test_console_script_has_no_traceback_on_bad_input(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[scene\n")
    proc = subprocess.run(
        [sys.executable, "-m", "harness.cli", "validate", str(bad)], capture_output=True, text=True
    )
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr and "TOML syntax error" in proc.stderr
