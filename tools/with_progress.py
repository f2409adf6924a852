"""Run a long build step with its progress shown: `python3 tools/with_progress.py LABEL -- CMD...`

The command's output goes to `build/logs/LABEL.log`. On a terminal one line is
redrawn: a bar where the output counts its steps (ninja's ``[12/40]``), else the
time so far and the output's last line. Off a terminal (CI logs) a line when the
step starts, at most one a minute while it runs (with the percentage where the
output counts steps) and one when it ends. When the command fails, the log's last
lines follow and its exit status is this script's. Standard library only: it runs
before anything is installed.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import threading
import time
from pathlib import Path

# Off a terminal, at most one line this often.
LOG_INTERVAL_S = 60.0
# A terminal's line is redrawn at most this often.
REDRAW_S = 0.2
# Lines of the log shown when the command fails.
TAIL_LINES = 40
_STEPS = re.compile(rb"\[(\d+)/(\d+)\]")


class _State:
    def __init__(self) -> None:
        self.fraction: float | None = None
        self.last = ""
        self.done = threading.Event()


def _read(proc: subprocess.Popen, log, state: _State) -> None:
    for line in proc.stdout:
        log.write(line)
        match = _STEPS.search(line)
        if match and int(match[2]) > 0:
            state.fraction = int(match[1]) / int(match[2])
        text = line.decode("utf-8", "replace").strip()
        if text:
            state.last = text
    state.done.set()


def _show(label: str, state: _State, start: float, terminal: bool) -> None:
    logged = start
    while not state.done.wait(REDRAW_S if terminal else 1.0):
        now = time.monotonic()
        elapsed = now - start
        if terminal:
            if state.fraction is not None:
                filled = int(30 * state.fraction)
                shown = f"[{'#' * filled}{'-' * (30 - filled)}] {state.fraction:4.0%}"
            else:
                shown = state.last[:50]
            sys.stderr.write(f"\r\033[K{label}: {elapsed:5.0f} s {shown}")
            sys.stderr.flush()
        elif now - logged >= LOG_INTERVAL_S:
            logged = now
            pct = f"{state.fraction:.0%}, " if state.fraction is not None else ""
            print(f"{label}: {pct}{elapsed:.0f} s so far", flush=True)


def main(argv: list[str]) -> int:
    if len(argv) < 3 or argv[1] != "--":
        print(__doc__.splitlines()[0], file=sys.stderr)
        return 2
    label, command = argv[0], argv[2:]
    logs = Path("build") / "logs"
    logs.mkdir(parents=True, exist_ok=True)
    path = logs / (re.sub(r"[^A-Za-z0-9]+", "-", label).strip("-") + ".log")
    terminal = sys.stderr.isatty() and not os.environ.get("CI")
    print(f"{label}: started (log: {path})", flush=True)
    start = time.monotonic()
    state = _State()
    with open(path, "wb") as log:
        proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        reader = threading.Thread(target=_read, args=(proc, log, state), daemon=True)
        reader.start()
        try:
            _show(label, state, start, terminal)
            status = proc.wait()
        except KeyboardInterrupt:
            proc.terminate()
            proc.wait()
            return 130
        reader.join()
    if terminal:
        sys.stderr.write("\r\033[K")
    elapsed = time.monotonic() - start
    if status == 0:
        print(f"{label}: done in {elapsed:.0f} s", flush=True)
        return 0
    print(f"{label}: FAILED (exit {status}) after {elapsed:.0f} s; the log's last lines:")
    tail = path.read_text(errors="replace").splitlines()[-TAIL_LINES:]
    print("\n".join(f"  {line}" for line in tail), flush=True)
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
