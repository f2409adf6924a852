"""`tracer validate SCENE...`: check scene files without rendering."""

from __future__ import annotations

import logging
import sys
from collections.abc import Sequence
from pathlib import Path

import tracer
from tracer.errors import one_line

from ..log import LOGGER
from ..scene_files import load_scene_files
from ..undeclared import undeclared_features


def validate(
    paths: Sequence[str | Path],
    allow_outside: bool = False,
    parameters: dict[str, str] | None = None,
) -> list[tracer.SceneError]:
    """Load every scene (a folder stands for its *.toml and *.xml): ``ok PATH`` on stdout
    for each good one, one line on stderr for each bad one (all are checked, not only up
    to the first bad one), and one warning line for a good one whose masks show a feature
    it does not declare (`harness.undeclared`; the exit status stays). `parameters` are
    the ``-D`` values of XML scenes: over several files, each takes those it uses, and
    one that none uses is an error (`SharedParameters`). Returns the errors."""
    errors = []
    for path, scene in load_scene_files(paths, allow_outside, parameters):
        if isinstance(scene, tracer.SceneError):
            errors.append(scene)
            print(f"tracer: error: {scene}", file=sys.stderr)
            continue
        print(f"ok {one_line(str(path))}")
        _warn_undeclared(path, scene)
    return errors


def _warn_undeclared(path: Path, scene: tracer.Scene) -> None:
    missing = undeclared_features(scene)
    if missing:
        logging.getLogger(LOGGER).warning(
            "warning: %s: its masks show %s, not declared in [scene] features"
            " (conformance does not judge them apart; see docs/scene-format.md)",
            one_line(str(path)),
            ", ".join(missing),
        )
