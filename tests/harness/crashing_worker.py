"""Task functions for test_worker_crash.py: spawned workers import them by name.

A task named "crash" ends its worker process at once (as a segfault or the OOM
killer would); a task named "crash-once" does so only the first time (a marker
file remembers), as a worker killed from outside would.
"""

from __future__ import annotations

import os
from pathlib import Path

from harness.commands.conform import SceneFailure


def square(task: tuple[str, int, str]) -> int:
    name, value, marker_dir = task
    marker = Path(marker_dir) / f"{name}-{value}.started"
    if name == "crash" or (name == "crash-once" and not marker.exists()):
        marker.touch()
        os._exit(139)
    return value * value


def judge(task: tuple) -> SceneFailure:
    """conform's judge for a scene named crash.toml dies; any other scene is "judged"."""
    path = Path(task[0])
    if path.stem == "crash":
        os._exit(139)
    return SceneFailure(f"judged {path.stem}")
