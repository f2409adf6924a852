"""An output path checked before any work: writable, and none of the run's inputs.

The inputs of a run are its scene files and every mesh file they name. An
output is the same file as an input when their resolved paths are equal or
when both exist and are one file (`os.path.samefile`: same device and inode),
so a symlink or a hard link to a scene is caught as well as its own name.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

from .atomic import check_writable, quote
from .errors import OutputError
from .scene import Mesh, Scene


def scene_inputs(scene: Scene) -> list[Path]:
    """The files `scene` was read from: its scene file and its mesh files."""
    files = [scene.path]
    for obj in scene.objects:
        if isinstance(obj, Mesh):
            files.append(obj.file if obj.file.is_absolute() else scene.path.parent / obj.file)
    return files


def _same_file(a: Path, b: Path) -> bool:
    try:
        if a.resolve() == b.resolve():
            return True
        return os.path.samefile(a, b)
    except (OSError, ValueError, RuntimeError):
        return False


def refuse_inputs(path: str | Path, inputs: Iterable[str | Path], option: str | None) -> None:
    """OutputError when `path` is one of `inputs` (by name, symlink or hard link)."""
    path = Path(path)
    for source in inputs:
        if _same_file(path, Path(source)):
            where = f"{option} {quote(path)}" if option else quote(path)
            raise OutputError(
                f"{where}: is an input of this run ({quote(source)}); not overwritten"
            )


def check_output(
    path: str | Path, inputs: Iterable[str | Path] = (), option: str | None = None
) -> Path:
    """`path` checked as an output: not an input, and writable (see `check_writable`)."""
    refuse_inputs(path, inputs, option)
    return check_writable(path, option)
