"""`tracer validate SCENE...`: check scene files without rendering."""

from __future__ import annotations

import sys
from collections.abc import Sequence
from pathlib import Path

import tracer
from tracer.errors import one_line


def validate(paths: Sequence[str | Path], allow_outside: bool = False) -> list[tracer.SceneError]:
    """Load every scene: ``ok PATH`` on stdout for each good one, one line on stderr for
    each bad one (all are checked, not only up to the first bad one). Returns the errors."""
    errors = []
    for path in paths:
        try:
            tracer.load_scene(path, allow_outside=allow_outside)
        except tracer.SceneError as err:
            errors.append(err)
            print(f"tracer: error: {err}", file=sys.stderr)
            continue
        print(f"ok {one_line(str(path))}")
    return errors
