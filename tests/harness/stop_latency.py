"""How long each command takes to stop after a signal to its own pid (DESIGN: 2 s).

    python -m tests.harness.stop_latency [--repeat N]

Per command: the signal, the exit status, and the seconds from the signal to
the process's exit (worst and median of N), checked against STOP_SECONDS; for
`conform -j 2`, also whether any worker outlived it. Exits 1 when a bound or a
status is missed. Each case waits until the command is inside its work (a
render under way, the workers started) before the signal.
"""

from __future__ import annotations

import argparse
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from tests.harness.stopping import (
    REPO,
    STOP_SECONDS,
    kill_all,
    start_cli,
    stop,
    wait_for_workers,
    wait_gone,
    write_slow_scene,
)

SHOWCASE = REPO / "scenes" / "tutorial-showcase.toml"
STATUS = {signal.SIGINT: 130, signal.SIGTERM: 143, signal.SIGHUP: 129}


def _after_line(prefix: str, wait: float) -> Callable[[subprocess.Popen], list[int]]:
    def ready(proc: subprocess.Popen) -> list[int]:
        assert proc.stdout.readline().startswith(prefix)
        time.sleep(wait)
        return []

    return ready


def _after_workers(count: int, wait: float) -> Callable[[subprocess.Popen], list[int]]:
    def ready(proc: subprocess.Popen) -> list[int]:
        pids = wait_for_workers(proc, count)
        time.sleep(wait)
        return pids

    return ready


def _after(wait: float) -> Callable[[subprocess.Popen], list[int]]:
    def ready(_proc: subprocess.Popen) -> list[int]:
        time.sleep(wait)
        return []

    return ready


def cases(folder: Path) -> list[tuple[str, list[str], Callable, int]]:
    slow = str(write_slow_scene(folder))
    more = [str(write_slow_scene(folder, f"slow{i}.toml")) for i in range(3)]
    out = str(folder / "out.exr")
    showcase = ["render", str(SHOWCASE), "-o", out, "--spp", "16384"]
    return [
        ("render (tracer)", ["render", slow, "-o", out], _after_line("rendering", 0.5), 0),
        ("render (mitsuba)", [*showcase, "--renderer", "mitsuba"], _after_line("rendering", 3), 0),
        # Workers starting (importing Mitsuba, deaf to signals inside C code), then rendering.
        ("conform -j 2 start", ["conform", *more, "-j", "2"], _after_workers(2, 0.5), 0),
        ("conform -j 2", ["conform", *more, "-j", "2"], _after_workers(2, 6.0), signal.SIGTERM),
        ("bench", ["bench", slow, "--spp", "1", "4"], _after(4.0), 0),
    ]


def measure(args: list[str], ready: Callable, signum: int) -> tuple[float, int, list[int]]:
    """(seconds to stop, exit status, workers still running after it)."""
    proc = start_cli(args)
    try:
        pids = ready(proc)
        seconds, _, _ = stop(proc, signum)
        left = wait_gone(pids, timeout=STOP_SECONDS)
    finally:
        kill_all(proc)
    return seconds, proc.returncode, left


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    repeat = parser.parse_args().repeat
    ok = True
    print(
        f"{'command':20s} {'signal':8s} {'exit':>4s} {'worst s':>8s} {'median s':>8s}  workers left"
    )
    with tempfile.TemporaryDirectory(prefix="stop-latency-") as tmp:
        for name, args, ready, other in cases(Path(tmp)):
            for signum in [signal.SIGINT] + ([other] if other else []):
                runs = [measure(args, ready, signum) for _ in range(repeat)]
                seconds = [r[0] for r in runs]
                statuses = sorted({r[1] for r in runs})
                left = sorted({p for r in runs for p in r[2]})
                good = max(seconds) <= STOP_SECONDS and statuses == [STATUS[signum]] and not left
                ok = ok and good
                print(
                    f"{name:20s} {signal.Signals(signum).name:8s}"
                    f" {','.join(map(str, statuses)):>4s} {max(seconds):8.2f}"
                    f" {statistics.median(seconds):8.2f}  {len(left)}{'' if good else '  MISSED'}",
                    flush=True,
                )
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
