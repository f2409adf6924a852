"""Progress of long work: a bar on a terminal; off one (CI logs, pipes) a line a minute.

Off a terminal nothing is printed for work shorter than `LOG_INTERVAL_S`: a log
gets one line per interval with the step and the percentage, and none for the
many short steps.
"""

from __future__ import annotations

import os
import sys
import time
from typing import TextIO

# Off a terminal, one line at most this often (and none before it has passed once).
LOG_INTERVAL_S = 60.0


class Progress:
    """Call with a fraction in [0, 1]: a bar on stderr when it is a terminal, else a
    line a minute."""

    # Redraw at most this often: a bar is for people, and terminals are slow.
    _MIN_INTERVAL_S = 0.1

    def __init__(self, label: str, stream: TextIO | None = None) -> None:
        self.label = label
        self.stream = stream or sys.stderr
        self.enabled = self.stream.isatty() and not os.environ.get("CI")
        self._last = 0.0
        self._start = time.monotonic()
        self._logged = self._start

    def __call__(self, fraction: float) -> None:
        now = time.monotonic()
        if not self.enabled:
            self._log_line(now, fraction)
            return
        if now - self._last < self._MIN_INTERVAL_S and fraction < 1.0:
            return
        self._last = now
        width = 30
        filled = int(round(width * min(max(fraction, 0.0), 1.0)))
        bar = "#" * filled + "-" * (width - filled)
        elapsed = now - self._start
        self.stream.write(f"\r{self.label} [{bar}] {fraction * 100:5.1f}% {elapsed:6.1f}s")
        if fraction >= 1.0:
            self.stream.write("\n")
        self.stream.flush()

    def _log_line(self, now: float, fraction: float) -> None:
        if now - self._logged < LOG_INTERVAL_S:
            return
        self._logged = now
        done = min(max(fraction, 0.0), 1.0) * 100
        self.stream.write(f"{self.label}: {done:.0f}% after {now - self._start:.0f} s\n")
        self.stream.flush()
