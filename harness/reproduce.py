"""The one-line command that reproduces a scene's verdict, for the log, JUnit and GitHub.

A suite scene is judged at its own spp with the suite's seed (`harness.conform`),
so its path and the planted faults are the whole command; the spp, seed and
build (tracer version and commit, `harness.build_info`) follow as a comment, so
a reader can tell whether the machine that reruns it has the same build.
"""

from __future__ import annotations

import shlex
from pathlib import Path

import tracer

from .build_info import build_commit
from .conform import SUITE_SEED, SceneResult


def reproduce_command(scene: SceneResult) -> str:
    """`tracer conform SCENE [--plant-fault F ...] [--refs DIR]  # spp N, seed S, build`."""
    words = ["tracer", "conform", shlex.quote(str(Path(scene.path).absolute()))]
    for fault in scene.faults:
        words += ["--plant-fault", shlex.quote(fault)]
    if scene.reference_store is not None:
        words += ["--refs", shlex.quote(str(Path(scene.reference_store).absolute()))]
    build = f"tracer {tracer.__version__} ({build_commit() or 'commit unknown'})"
    return f"{' '.join(words)}  # spp {scene.spp}, seed {SUITE_SEED}, {build}"
