"""A progress bar on a terminal; silent in CI logs and pipes."""

from __future__ import annotations

import os
import sys
import time
from typing import TextIO


class Progress:
    """Call with a fraction in [0, 1]; draws on stderr only when it is a terminal."""

    # Redraw at most this often: a bar is for people, and terminals are slow.
    _MIN_INTERVAL_S = 0.1

    def __init__(self, label: str, stream: TextIO | None = None) -> None:
        self.label = label
        self.stream = stream or sys.stderr
        self.enabled = self.stream.isatty() and not os.environ.get("CI")
        self._last = 0.0
        self._start = time.monotonic()

    def __call__(self, fraction: float) -> None:
        now = time.monotonic()
        if not self.enabled or (now - self._last < self._MIN_INTERVAL_S and fraction < 1.0):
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
