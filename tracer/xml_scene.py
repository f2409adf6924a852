"""Mitsuba scenes (an XML file, or a Mitsuba dictionary) through the TOML validator.

The scene is mapped onto the scene format's tree (`tracer.mitsuba_dict`) and
validated by `tracer.loader.scene_from_tree` exactly as a TOML file is; an
error the validator finds in that tree is reported at the XML element it came
from (``scene.xml: line 12: shape 'sphere': objects[0].radius: ...``). A file
`tracer export` wrote carries the source model (`tracer.embedded_model`); while
its body is as exported, that model is the scene, so export then import gives
back an equal scene.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Any

from .embedded_model import embedded_tree
from .errors import SceneError
from .loader import scene_from_tree
from .mitsuba_dict import Mapped, scene_tree
from .mitsuba_xml import read_mitsuba_xml
from .scene import Scene


def _located(err: SceneError, mapped: Mapped) -> SceneError:
    """`err` (naming a tree key) moved to the element that key came from."""
    best = ""
    for key in mapped.where:
        if err.key == key or err.key.startswith((key + ".", key + "[")):
            best = max(best, key, key=len)
    if not best:
        return err
    at = mapped.where[best]
    return at.fail(f"{err.key}: {err.message}")


def _source(sources: tuple[tuple[Path, bytes], ...], parameters: dict[str, str]) -> bytes:
    """Every file read, named and sized, and the caller's parameters, so a cache key
    covers the includes and ``-D`` values too."""
    files = b"".join(f"{p.name}:{len(d)}:".encode() + d for p, d in sources)
    given = json.dumps(sorted(parameters.items())).encode()
    return files + f"parameters:{len(given)}:".encode() + given if parameters else files


def scene_from_mitsuba(
    spec: dict[str, Any], path: Path, source: bytes, allow_outside: bool = False
) -> Scene:
    """Validate Mitsuba scene dictionary `spec` (read from `path`) into a `Scene`."""
    mapped = scene_tree(spec, path)
    if not source:
        source = json.dumps(mapped.tree, sort_keys=True).encode()
    try:
        return scene_from_tree(path, source, mapped.tree, allow_outside)
    except SceneError as err:
        raise _located(err, mapped) from None


def xml_source(path: Path, parameters: dict[str, str]) -> bytes:
    """The `source` a scene loaded from `path` with `parameters` gets: its files as they
    are now, read again (a reference render checks that they have not changed)."""
    return _source(read_mitsuba_xml(path, True, parameters).sources, parameters)


def _parameter(name: str, value: Any) -> str:
    """A ``-D`` value as the file's text takes it: a string, or a number or bool written
    as Mitsuba's ``load_file(path, name=value)`` writes it."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int | float | str):
        return str(value)
    raise TypeError(
        f"parameter '{name}': expected a string or a number, got {type(value).__name__}"
    )


def load_xml_scene(
    path: Path, allow_outside: bool = False, parameters: dict[str, str] | None = None
) -> Scene:
    """Read and validate the Mitsuba 3 XML scene at `path`; `parameters` give ``$name``
    values, as Mitsuba's ``-D name=value`` (they win over the file's ``<default>``)."""
    parameters = {str(k): _parameter(k, v) for k, v in (parameters or {}).items()}
    read = read_mitsuba_xml(path, allow_outside, parameters)
    source = _source(read.sources, parameters)
    tree = embedded_tree(read.sources[0][1], path)
    if tree is not None:
        scene = scene_from_tree(path, source, tree, allow_outside)
    else:
        scene = scene_from_mitsuba(read.spec, path, source, allow_outside)
    return dataclasses.replace(scene, parameters=tuple(sorted(parameters.items())))
