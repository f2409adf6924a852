"""Helpers to start the CLI as a process, stop it with a signal, and see what remains.

Shared by test_interrupt.py (loose bounds) and stop_latency.py (the figures).
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).parents[2]
SCENE = REPO / "scenes" / "sphere-one-light.toml"
# The project's bound on how long a stop may take, and the tests' looser one
# (a shared 2-core machine may stall for seconds).
STOP_SECONDS = 2.0
LOOSE_STOP_SECONDS = 10.0


def write_slow_scene(folder: Path, name: str = "slow.toml") -> Path:
    """A valid 160x120 scene at 16384 spp: its tracer render takes minutes on 2 cores."""
    text = SCENE.read_text()
    for old, new in (("width = 161", "width = 160"), ("height = 121", "height = 120")):
        text = text.replace(old, new)
    path = folder / name
    path.write_text(text.replace("spp = 256", "spp = 16384"))
    return path


def start_cli(args: list[str], cwd: Path | None = None) -> subprocess.Popen:
    """`python -m harness.cli ARGS` in its own session, so `kill_all` can end it all."""
    return subprocess.Popen(
        [sys.executable, "-m", "harness.cli", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=cwd,
        start_new_session=True,
    )


def children(pid: int) -> list[int]:
    """The pids whose parent is `pid` (read from /proc)."""
    out = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                stat = Path(f"/proc/{entry}/stat").read_text()
            except OSError:
                continue
            if int(stat.rsplit(")", 1)[1].split()[1]) == pid:
                out.append(int(entry))
    return out


def _cmdline(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode()
    except OSError:
        return ""


def workers(pid: int) -> list[int]:
    """The multiprocessing workers `pid` spawned."""
    return [c for c in children(pid) if "spawn_main" in _cmdline(c)]


def wait_for_workers(proc: subprocess.Popen, count: int, timeout: float = 30.0) -> list[int]:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and proc.poll() is None:
        found = workers(proc.pid)
        if len(found) >= count:
            return found
        time.sleep(0.05)
    raise AssertionError(f"{count} workers did not start in {timeout} s")


def alive(pids: list[int]) -> list[int]:
    """Those of `pids` that still run (zombies count as gone)."""
    out = []
    for pid in pids:
        try:
            state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if state != "Z":
            out.append(pid)
    return out


def wait_gone(pids: list[int], timeout: float = LOOSE_STOP_SECONDS) -> list[int]:
    """Wait up to `timeout` for `pids` to end; those still running."""
    deadline = time.monotonic() + timeout
    while alive(pids) and time.monotonic() < deadline:
        time.sleep(0.05)
    return alive(pids)


def stop(proc: subprocess.Popen, signum: int, timeout: float = LOOSE_STOP_SECONDS) -> tuple:
    """Send `signum` to the CLI's own pid; (seconds until it exited, stdout, stderr)."""
    sent = time.monotonic()
    proc.send_signal(signum)
    try:
        proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        return float("inf"), "", ""
    seconds = time.monotonic() - sent
    out, err = proc.communicate(timeout=timeout)
    return seconds, out, err


def kill_all(proc: subprocess.Popen) -> None:
    """End the CLI's whole session (a failed test must not leave renders running)."""
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    proc.wait()


def leftovers(folder: Path) -> list[str]:
    """Temporary files of ours left in `folder` (tree)."""
    return [
        str(p)
        for p in folder.rglob("*")
        if "tracer-tmp" in p.name or p.name.endswith(".tmp") or p.name.startswith(".")
    ]
