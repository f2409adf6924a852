"""Exit statuses that tell a crash (3) from a failed gate (1), a refused input (2), a
timeout (124) and a stop (130): one line each, the traceback only under --debug."""

import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import pytest

from harness.cli import main
from tests.harness.stopping import SCENE, write_slow_scene

SCENES = SCENE.parent


def exit_status(args: list[str]) -> int:
    try:
        return main(args)
    except SystemExit as exit_:
        return int(exit_.code)


def _boom(*_args, **_kwargs):
    raise ZeroDivisionError("the message\nover two lines")


# Each command, the function its dispatch calls, and arguments that reach it.
COMMANDS = {
    "render": ("harness.commands.render.render_scene", [str(SCENE), "-o", "x.png"]),
    "validate": ("harness.commands.validate.validate", [str(SCENE)]),
    "compare": ("harness.commands.compare.compare", ["a.png", "b.png"]),
    "conform": ("harness.commands.conform.run_conform", [str(SCENE)]),
    "bench": ("harness.commands.bench.run_bench", [str(SCENE)]),
    "export": ("harness.commands.export.export", [str(SCENE), "-o", "x.xml"]),
}


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_a_bug_in_any_command_exits_3_with_one_line(command, monkeypatch, tmp_path, capsys):
    target, args = COMMANDS[command]
    monkeypatch.setattr(target, _boom)
    monkeypatch.chdir(tmp_path)
    assert exit_status([command, *args]) == 3
    err = capsys.readouterr().err
    assert err == (
        f"tracer: internal error in {command}: ZeroDivisionError: the message over two lines"
        " (please report; rerun with --debug for the traceback)\n"
    )


def test_debug_prints_the_traceback_too(monkeypatch, capsys):
    monkeypatch.setattr("harness.commands.validate.validate", _boom)
    assert exit_status(["--debug", "validate", str(SCENE)]) == 3
    err = capsys.readouterr().err
    assert err.startswith("Traceback (most recent call last):")
    assert "in _boom" in err
    assert err.splitlines()[-1].startswith("tracer: internal error in validate: ZeroDivisionError")


def test_mitsuba_unavailable_stays_a_user_error(monkeypatch, capsys):
    from reference.variant import ReferenceUnavailable

    def unavailable(*_args, **_kwargs):
        raise ReferenceUnavailable("no variant runs here")

    monkeypatch.setattr("harness.commands.render.render_scene", unavailable)
    assert exit_status(["render", str(SCENE), "-o", "x.png"]) == 2
    assert capsys.readouterr().err == "tracer: error: no variant runs here\n"


# Raises KeyboardInterrupt in the import of numpy, as a Ctrl-C there would.
_CTRL_C_DURING_IMPORT = """
import runpy, sys

class CtrlC:
    def find_spec(self, name, path=None, target=None):
        if name == "numpy":
            raise KeyboardInterrupt
        return None

sys.meta_path.insert(0, CtrlC())
runpy.run_module("harness.cli", run_name="__main__")
"""


def test_ctrl_c_during_import_exits_130_without_a_traceback():
    proc = subprocess.run(
        [sys.executable, "-c", _CTRL_C_DURING_IMPORT, "validate", str(SCENE)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert (proc.returncode, proc.stderr) == (130, "tracer: interrupted\n")


def test_render_timeout_exits_124_naming_the_budget_and_writes_nothing(tmp_path, capsys):
    scene = write_slow_scene(tmp_path)
    out = tmp_path / "out.png"
    assert exit_status(["render", str(scene), "-o", str(out), "--timeout", "0.3"]) == 124
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "time budget of 0.3 s" in err and "--timeout" in err
    assert not out.exists()
    assert exit_status(["render", str(scene), "-o", str(out), "--timeout", "0"]) == 2


def test_conform_refuses_every_bad_scene_before_rendering_any(tmp_path, capsys):
    bad = []
    for i, key in enumerate(("radius = 1.0", "fov = 40")):
        path = tmp_path / f"bad{i}.toml"
        path.write_text(SCENE.read_text().replace(key, key.split("=")[0] + "= -1.0"))
        bad.append(path)
    out = tmp_path / "results.json"
    assert exit_status(["conform", str(bad[0]), str(SCENE), str(bad[1]), "--json", str(out)]) == 2
    captured = capsys.readouterr()
    lines = captured.err.splitlines()
    assert len(lines) == 2
    assert lines[0].startswith(f"tracer: error: {bad[0]}: objects[0].radius")
    assert lines[1].startswith(f"tracer: error: {bad[1]}: camera.fov")
    assert captured.out == "" and not out.exists()


def _judged(passed: bool):
    """A stand-in for conform_scene that judges without rendering."""

    def judge(scene, **_kwargs):
        from harness.conform import error_result

        failures = () if passed else ("image: SSIM 0.5 < 0.99",)
        result = error_result(scene, "unused")
        return dataclasses.replace(result, passed=passed, failures=failures, error=None)

    return judge


def test_conform_records_a_crash_and_a_timeout_and_goes_on(tmp_path, monkeypatch, capsys):
    import harness.commands.conform as command

    real = command.conform_scene
    fake = {"fails": _judged(False), "passes": _judged(True)}

    def conform_scene(scene, **kwargs):
        stem = Path(scene.path).stem
        if stem == "crashes":
            raise RuntimeError("a bug of ours")
        return fake[stem](scene, **kwargs) if stem in fake else real(scene, **kwargs)

    monkeypatch.setattr(command, "conform_scene", conform_scene)
    paths = [write_slow_scene(tmp_path, "hangs.toml")]
    for name in ("crashes", "fails", "passes"):
        paths.append(tmp_path / f"{name}.toml")
        paths[-1].write_text(SCENE.read_text())
    out = tmp_path / "results.json"
    args = ["conform", *map(str, paths), "--scene-timeout", "0.5", "--json", str(out)]
    assert exit_status(args) == 3  # a scene error outranks a failed gate
    rows = capsys.readouterr().out.splitlines()[:4]
    assert rows[0].startswith("ERROR hangs") and "time budget of 0.5 s" in rows[0]
    assert rows[1].startswith("ERROR crashes") and "RuntimeError: a bug of ours" in rows[1]
    assert rows[2].startswith("FAIL  fails") and rows[3].startswith("PASS  passes")
    record = json.loads(out.read_text())
    errors = [s["error"] for s in record["scenes"]]
    assert "time budget of 0.5 s" in errors[0] and "a bug of ours" in errors[1]
    assert errors[2:] == [None, None] and record["counts"]["errors"] == 2
    assert exit_status(args[:1] + args[3:5] + args[-2:]) == 1  # fails + passes only
