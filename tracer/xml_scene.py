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


def _source(sources: tuple[tuple[Path, bytes], ...]) -> bytes:
    """Every file read, named and sized, so a cache key covers the includes too."""
    return b"".join(f"{p.name}:{len(d)}:".encode() + d for p, d in sources)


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


def load_xml_scene(path: Path, allow_outside: bool = False) -> Scene:
    """Read and validate the Mitsuba 3 XML scene at `path`."""
    read = read_mitsuba_xml(path, allow_outside)
    tree = embedded_tree(read.sources[0][1])
    if tree is not None:
        return scene_from_tree(path, _source(read.sources), tree, allow_outside)
    return scene_from_mitsuba(read.spec, path, _source(read.sources), allow_outside)
