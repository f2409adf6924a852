"""Ctrl-C: a render stops within 2 s with exit status 130 and writes nothing."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

SCENE = Path(__file__).parents[2] / "scenes" / "tutorial-showcase.toml"
# DESIGN.md's bound on how long a stop may take.
STOP_SECONDS = 2.0


def interrupt_render(tmp_path: Path, extra: list[str], wait: float) -> None:
    """Start `tracer render`, send SIGINT `wait` s into the render, check how it stops."""
    out = tmp_path / "out.exr"
    # 16384 spp of a 320x240 scene takes minutes: it is surely still running.
    args = ["render", str(SCENE), "-o", str(out), "--spp", "16384", *extra]
    proc = subprocess.Popen(
        [sys.executable, "-m", "harness.cli", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert proc.stdout.readline().startswith("rendering")
    time.sleep(wait)  # into the render loop
    assert proc.poll() is None
    sent = time.monotonic()
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    stopped = time.monotonic() - sent
    assert proc.returncode == 130, err
    assert stopped < STOP_SECONDS, f"took {stopped:.2f} s to stop"
    assert "Traceback" not in err
    assert os.listdir(tmp_path) == []


def test_ctrl_c_stops_a_render_with_130_and_no_output(tmp_path):
    interrupt_render(tmp_path, [], wait=0.3)


def test_ctrl_c_stops_a_mitsuba_reference_within_a_pass(tmp_path):
    # A pass (64 spp of 320x240, one kernel launch) takes about 2.5 s here, so
    # 3 s in is inside one; the stop must not wait for that pass to end.
    interrupt_render(tmp_path, ["--renderer", "mitsuba"], wait=3.0)
