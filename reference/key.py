"""What a reference render depends on, named part by part, without Mitsuba.

A reference is a function of its *parts*: the scene file's bytes (an XML
scene's `source` holds its includes and ``-D`` parameters too), whether the
file itself is rendered (`reference.file_scene`) or the model, every mesh
file's bytes, the scene model as loaded (so a loader default change is a miss
too), spp, seed, sampler, and `REFERENCE_CODE_VERSION`, a hash of this
package's own source; and of the Mitsuba version and variant that render it.
`cache_key` is one sha256 over all of them: the name of a cache entry
(`reference.cache`) and the key a reference store records (`harness.reference_store`).

This module imports no Mitsuba, so a machine without it can tell whether a
stored reference still matches its scene, and say which part changed.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np

from tracer.scene import Mesh, Scene

# Bump when the cache entry layout changes, so old entries are misses, not errors.
ENTRY_FORMAT = 2
_PACKAGE = Path(__file__).resolve().parent
# The parts of `key_parts`, in key order, with the words a staleness message uses.
PART_NAMES = {
    "scene": "scene bytes",
    "rendered": "what is rendered (the XML file or the model)",
    "meshes": "mesh bytes",
    "model": "scene model as loaded",
    "spp": "spp",
    "seed": "seed",
    "sampler": "sampler",
    "code": "reference code version",
}


def code_version() -> str:
    """sha256 (16 hex digits) over the reference package's *.py files, names and bytes."""
    digest = hashlib.sha256()
    for path in sorted(_PACKAGE.glob("*.py")):
        digest.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest()[:16]


REFERENCE_CODE_VERSION = code_version()


def is_file_scene(scene: Scene) -> bool:
    """Whether `scene` was read from a Mitsuba XML file that Mitsuba can read again."""
    return scene.path.suffix.lower() == ".xml" and scene.path.is_file()


def _mesh_bytes(scene: Scene, mesh: Mesh) -> bytes:
    path = mesh.file if mesh.file.is_absolute() else scene.path.parent / mesh.file
    try:
        return path.read_bytes()
    except OSError:
        # A mesh built in code has no file: its arrays are its content.
        return np.ascontiguousarray(mesh.vertices).tobytes() + mesh.faces.tobytes()


def _model_text(scene: Scene) -> str:
    """The loaded model, minus mesh arrays (hashed from their files)."""
    objects = [
        f"Mesh({o.file}, {o.material}, {o.dropped})" if isinstance(o, Mesh) else repr(o)
        for o in scene.objects
    ]
    parts = [scene.camera, scene.render, sorted(scene.materials.items()), scene.lights, objects]
    return repr(parts)


def _sha(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def key_parts(
    scene: Scene, spp: int, seed: int, sampler: str, code: str | None = None
) -> dict[str, str]:
    """The parts of a reference's key (`PART_NAMES`): digests of the bytes, the settings as text.

    `code` is the reference code's version (default `REFERENCE_CODE_VERSION`, read at the call).
    """
    meshes = hashlib.sha256()
    for mesh in (o for o in scene.objects if isinstance(o, Mesh)):
        data = _mesh_bytes(scene, mesh)
        meshes.update(f"{len(data)}:".encode() + data)
    return {
        "scene": _sha(scene.source),
        "rendered": "file" if is_file_scene(scene) else "model",
        "meshes": meshes.hexdigest(),
        "model": _sha(_model_text(scene).encode()),
        "spp": str(int(spp)),
        "seed": str(int(seed)),
        "sampler": sampler,
        "code": code or REFERENCE_CODE_VERSION,
    }


def key_of_parts(parts: dict[str, str], mitsuba_version: str, variant: str) -> str:
    """The sha256 key (hex) of a reference with these parts, by this Mitsuba and variant."""
    digest = hashlib.sha256()
    fields = [("format", str(ENTRY_FORMAT))] + [(n, parts[n]) for n in PART_NAMES]
    fields += [("mitsuba", mitsuba_version), ("variant", variant)]
    for label, value in fields:
        data = value.encode()
        digest.update(f"{label}:{len(data)}:".encode() + data)
    return digest.hexdigest()


def changed_parts(old: dict[str, str], new: dict[str, str]) -> list[str]:
    """What differs between two parts records, as `PART_NAMES` words, e.g. ``spp 512 -> 256``."""
    out = []
    for name, words in PART_NAMES.items():
        a, b = old.get(name), new.get(name)
        if a != b:
            out.append(f"{words} {_short(a)} -> {_short(b)}")
    return out


def _short(value: str | None) -> str:
    """A part as a message shows it: a digest cut to 12 hex digits, "none" when absent."""
    return "none" if value is None else value[:12]
