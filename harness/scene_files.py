"""The scene files a command line names: files as given, and each folder's scenes."""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

import tracer
from tracer.errors import UnusedParameters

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


@dataclass
class SharedParameters:
    """``-D`` values given to several scene files at once (a folder, many paths):
    each XML file takes those its ``$name``s use, and a value that no file uses is
    the mistake Mitsuba refuses in one file (`unused_error`)."""

    given: dict[str, str]
    used: set[str] = field(default_factory=set)

    def unused_error(self) -> tracer.SceneError | None:
        unused = sorted(set(self.given) - self.used)
        if not unused:
            return None
        names = ", ".join(f"${name}" for name in unused)
        return tracer.SceneError("-D", "", f"{names}: used by none of the scene files")


def load_scene_files(
    paths: Sequence[str | Path],
    allow_outside: bool = False,
    parameters: dict[str, str] | None = None,
) -> Iterator[tuple[Path, tracer.Scene | tracer.SceneError]]:
    """Each scene file of `paths` (`scene_files`) with its scene or the error that
    refused it, every file tried. Over several files the ``-D`` `parameters` are
    shared (`SharedParameters`): one that no file uses comes last, as the error of
    the path ``-D``."""
    files = scene_files(paths)
    several = parameters and len(files) > 1
    shared = SharedParameters(dict(parameters)) if several else None
    for path in files:
        try:
            yield path, load_scene_file(path, allow_outside, parameters, shared)
        except tracer.SceneError as err:
            yield path, err
    if shared is not None and (err := shared.unused_error()) is not None:
        yield Path("-D"), err


def load_scene_file(
    path: Path,
    allow_outside: bool = False,
    parameters: dict[str, str] | None = None,
    shared: SharedParameters | None = None,
) -> tracer.Scene:
    """`tracer.load_scene`, with ``-D`` `parameters` for an XML scene only (a TOML
    scene beside it in a folder has no ``$name``). With `shared`, the file takes only
    the `parameters` it uses, and those are added to `shared.used`.

    An XML scene declares no features: the importer names those its content shows
    (kinds, lights, reflection, ...), and here the mask-bearing words a probe render
    shows are added (shadow, interreflection: `harness.undeclared`), so their pixels
    are judged apart as a TOML scene's declared ones are.
    """
    path = Path(path)
    xml = path.suffix.lower() == ".xml"
    if not xml:
        return tracer.load_scene(path, allow_outside=allow_outside)
    given = dict(parameters or {})
    try:
        scene = tracer.load_scene(path, allow_outside=allow_outside, parameters=given)
    except UnusedParameters as err:
        if shared is None:
            raise
        given = {k: v for k, v in given.items() if k not in err.names}
        scene = tracer.load_scene(path, allow_outside=allow_outside, parameters=given)
    if shared is not None:
        shared.used |= set(given)
    return with_shown_features(scene)


def with_shown_features(scene: tracer.Scene) -> tracer.Scene:
    """`scene` with the mask-bearing features its probe shows added after its own."""
    from .undeclared import undeclared_features

    words = (*scene.info.features, *undeclared_features(scene))
    return replace(scene, info=replace(scene.info, features=words))
