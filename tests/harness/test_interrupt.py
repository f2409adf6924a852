"""Stops: SIGINT, SIGTERM and SIGHUP end every command quickly, its workers too, with
130, 143 and 129, and leave nothing behind (no output, no temporary file).

The signal goes to the command's own pid, as `kill` or CI sends it. The bounds are
loose (a shared machine stalls); `python -m tests.harness.stop_latency` measures them.
"""

import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests.harness.stopping import (
    LOOSE_STOP_SECONDS,
    STOP_SECONDS,
    kill_all,
    leftovers,
    start_cli,
    stop,
    wait_for_workers,
    wait_gone,
    write_slow_scene,
)

SCENE = Path(__file__).parents[2] / "scenes" / "tutorial-showcase.toml"


def interrupt_render(tmp_path: Path, extra: list[str], wait: float) -> None:
    """Start `tracer render`, send SIGINT `wait` s into the render, check how it stops."""
    out = tmp_path / "out.exr"
    # 16384 spp of a 320x240 scene takes minutes: it is surely still running.
    proc = start_cli(["render", str(SCENE), "-o", str(out), "--spp", "16384", *extra])
    try:
        assert proc.stdout.readline().startswith("rendering")
        time.sleep(wait)  # into the render loop
        assert proc.poll() is None
        stopped, _, err = stop(proc, signal.SIGINT)
    finally:
        kill_all(proc)
    assert proc.returncode == 130, err
    assert stopped < STOP_SECONDS, f"took {stopped:.2f} s to stop"
    assert "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


def test_ctrl_c_stops_a_render_with_130_and_no_output(tmp_path):
    interrupt_render(tmp_path, [], wait=0.3)


def test_ctrl_c_stops_a_mitsuba_reference_within_a_pass(tmp_path):
    # A pass (64 spp of 320x240, one kernel launch) takes about 2.5 s here, so
    # 3 s in is inside one; the stop must not wait for that pass to end.
    interrupt_render(tmp_path, ["--renderer", "mitsuba"], wait=3.0)


@pytest.mark.parametrize(("signum", "status"), [(signal.SIGTERM, 143), (signal.SIGHUP, 129)])
def test_a_termination_signal_stops_a_render_with_its_status(tmp_path, signum, status):
    scene = write_slow_scene(tmp_path)
    proc = start_cli(["render", str(scene), "-o", str(tmp_path / "out.png")])
    try:
        assert proc.stdout.readline().startswith("rendering")
        time.sleep(0.3)
        stopped, _, err = stop(proc, signum)
    finally:
        kill_all(proc)
    assert proc.returncode == status, err
    assert stopped < LOOSE_STOP_SECONDS
    assert err.strip() == f"tracer: terminated ({signal.Signals(signum).name})"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["slow.toml"]


@pytest.mark.parametrize(("signum", "status"), [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_a_signal_stops_conform_and_its_workers(tmp_path, signum, status):
    scenes = [str(write_slow_scene(tmp_path, f"slow{i}.toml")) for i in range(3)]
    out = tmp_path / "results.json"
    proc = start_cli(["conform", *scenes, "-j", "2", "--json", str(out)])
    try:
        pids = wait_for_workers(proc, 2)
        time.sleep(2.0)  # the workers import, then render (minutes each)
        assert proc.poll() is None
        stopped, _, err = stop(proc, signum)
        left = wait_gone(pids)
    finally:
        kill_all(proc)
    assert proc.returncode == status, err
    assert stopped < LOOSE_STOP_SECONDS
    assert left == [], f"workers {left} outlived the run"
    assert "Traceback" not in err
    assert not out.exists() and leftovers(tmp_path) == []


def test_workers_leave_when_conform_is_killed(tmp_path):
    scenes = [str(write_slow_scene(tmp_path, f"slow{i}.toml")) for i in range(2)]
    proc = start_cli(["conform", *scenes, "-j", "2"])
    try:
        pids = wait_for_workers(proc, 2)
        time.sleep(1.0)
        proc.kill()  # SIGKILL: no handler runs in the parent
        proc.wait(timeout=LOOSE_STOP_SECONDS)
        left = wait_gone(pids)
    finally:
        kill_all(proc)
    assert left == [], f"workers {left} outlived their parent"


# Opens an output as every command does (a temporary name, renamed at the end),
# then is terminated while it holds it.
_TERMINATED_WHILE_WRITING = """
import os, signal, sys, time
import harness.commands.export as command
from tracer.atomic import atomic_path

def export(scene, output, spp, *args, **kwargs):
    with atomic_path(output) as tmp:
        tmp.write_bytes(b"half")
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(30)

command.export = export
from harness.cli import main
sys.exit(main(sys.argv[1:]))
"""


def test_termination_removes_the_temporary_file_being_written(tmp_path):
    out = tmp_path / "out" / "scene.xml"
    out.parent.mkdir()
    argv = ["export", str(SCENE), "-o", str(out)]
    proc = subprocess.run(
        [sys.executable, "-c", _TERMINATED_WHILE_WRITING, *argv],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 143, proc.stderr
    assert list(out.parent.iterdir()) == []


# A Ctrl-C while exporting, then a second one during the cleanup that follows:
# in the command's own stop handling ("cleanup": where it asks whether a Mitsuba
# pass still runs) or in the interpreter's teardown after it ("teardown": an
# atexit hook, as the process pool's thread joins are).
_INTERRUPTED_TWICE = """
import atexit, os, signal, sys, time, types
import harness.commands.export as command
from tracer.atomic import atomic_path

def second_ctrl_c():
    os.kill(os.getpid(), signal.SIGINT)
    time.sleep(5)  # the cleanup goes on: the signal must end it at once, silently
    return False

if sys.argv[1] == "cleanup":
    sys.modules["reference.render"] = types.SimpleNamespace(pass_in_flight=second_ctrl_c)
else:
    atexit.register(second_ctrl_c)

def export(scene, output, spp, *args, **kwargs):
    with atomic_path(output) as tmp:
        tmp.write_bytes(b"half")
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(30)

command.export = export
from harness.cli import main
sys.exit(main(sys.argv[2:]))
"""


@pytest.mark.parametrize("where", ["cleanup", "teardown"])
def test_a_second_ctrl_c_during_the_cleanup_prints_no_traceback(tmp_path, where):
    out = tmp_path / "out" / "scene.xml"
    out.parent.mkdir()
    argv = [where, "export", str(SCENE), "-o", str(out)]
    proc = subprocess.run(
        [sys.executable, "-c", _INTERRUPTED_TWICE, *argv],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 130, proc.stderr
    assert proc.stderr == "tracer: interrupted\n"
    assert list(out.parent.iterdir()) == []
