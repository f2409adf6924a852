"""The scene files a command line names: files as given, and each folder's scenes."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path

import tracer

# What a folder holds that is a scene: TOML scenes and Mitsuba 3 XML scenes.
SCENE_SUFFIXES = (".toml", ".xml")


def scene_files(paths: Sequence[str | Path]) -> list[Path]:
    """`paths` with each folder replaced by its `*.toml` and `*.xml` files (sorted, not
    recursing: an XML file's includes usually live in a subfolder)."""
    out: list[Path] = []
    for p in map(Path, paths):
        if p.is_dir():
            out += sorted(f for f in p.iterdir() if f.suffix.lower() in SCENE_SUFFIXES)
        else:
            out.append(p)
    return out


def load_scene_file(
    path: Path, allow_outside: bool = False, parameters: dict[str, str] | None = None
) -> tracer.Scene:
    """`tracer.load_scene`, with ``-D`` `parameters` for an XML scene only (a TOML
    scene beside it in a folder has no ``$name``).

    An XML scene declares no features: the importer names those its content shows
    (kinds, lights, reflection, ...), and here the mask-bearing words a probe render
    shows are added (shadow, interreflection: `harness.undeclared`), so their pixels
    are judged apart as a TOML scene's declared ones are.
    """
    path = Path(path)
    xml = path.suffix.lower() == ".xml"
    scene = tracer.load_scene(
        path, allow_outside=allow_outside, parameters=parameters if xml else None
    )
    return with_shown_features(scene) if xml else scene


def with_shown_features(scene: tracer.Scene) -> tracer.Scene:
    """`scene` with the mask-bearing features its probe shows added after its own."""
    from .undeclared import undeclared_features

    words = (*scene.info.features, *undeclared_features(scene))
    return replace(scene, info=replace(scene.info, features=words))
