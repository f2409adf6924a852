"""`tracer validate SCENE...`: check scene files without rendering."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import tracer


def validate(paths: Sequence[str | Path], allow_outside: bool = False) -> list[tracer.Scene]:
    """Load every scene; raises the first SceneError. Returns the scenes."""
    scenes = []
    for path in paths:
        scenes.append(tracer.load_scene(path, allow_outside=allow_outside))
        print(f"ok {path}")
    return scenes
