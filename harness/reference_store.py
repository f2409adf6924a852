"""A reference store: the suite's Mitsuba references in a folder one can commit, cache or upload.

`tracer refs save DIR` copies what `tracer conform` reads from the reference
cache (the two half-spp renders of each scene, `harness.conform.reference_halves`)
into DIR; `tracer conform --refs DIR` reads them back with no Mitsuba installed.

Layout (every file listed in DIR's `.tracer-manifest.json`, `harness.output_dir`)::

    DIR/store.json                    the index: schema, and per entry its halves
    DIR/<name>/half-<seed>.exr        a half's image, float32 linear RGB (any EXR viewer)
    DIR/<name>/masks-<seed>.npz       its masks: kinds, shadowed, reflected

An entry's `<name>` is the scene's path relative to the deepest folder holding
every scene saved with it (`blend.toml`, `bench/showcase-640.toml`); a scene
finds its entry by the longest name its own path ends with. Each half records
its full cache key (`reference.key`), the key's parts, the Mitsuba version and
variant, and the sha256 of its two files. An entry whose parts differ from the
scene's now (scene bytes, meshes, model, spp, seed, sampler, the reference
code's version) is stale: `check` names each part that changed, and the run
refuses it before any render, never rendering it again in silence.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import tracer
from reference.key import changed_parts, key_of_parts, key_parts
from tracer.atomic import quote

from .errors import UsageError

STORE_FILE = "store.json"
SCHEMA = "tracer-reference-store"
SCHEMA_VERSION = 1
# The writer the manifest records for every file of a store (save and approve alike).
WRITER = "tracer refs"
MASKS = ("kinds", "shadowed", "reflected")


@dataclass(frozen=True, eq=False)
class StoredReference:
    """One half read back from a store: the attributes conform reads of a `ReferenceRender`."""

    image: np.ndarray
    kinds: np.ndarray
    shadowed: np.ndarray
    reflected: np.ndarray
    variant: str
    mitsuba_version: str
    spp: int
    passes: int
    seconds: float
    compile_seconds: float | None = None
    from_cache: bool = True


def _exr_bytes(image: np.ndarray) -> bytes:
    import OpenEXR

    rgb = np.ascontiguousarray(image, dtype=np.float32)
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    buf = io.BytesIO()
    with OpenEXR.File(header, {"RGB": rgb}) as f:
        f.write(buf)
    return buf.getvalue()


def _masks_bytes(ref) -> bytes:
    buf = io.BytesIO()
    np.savez_compressed(buf, **{m: getattr(ref, m) for m in MASKS})
    return buf.getvalue()


def half_files(name: str, seed: int) -> dict[str, str]:
    """The relative paths of one half's files in the store."""
    return {"image": f"{name}/half-{seed}.exr", "masks": f"{name}/masks-{seed}.npz"}


def entry_files(
    name: str, scene: tracer.Scene, halves: Sequence[tuple[int, int]], refs: Sequence, sampler: str
) -> tuple[dict, dict[str, bytes]]:
    """The store record of a scene's halves ((spp, seed) each, rendered as `refs`); its files."""
    records, files = [], {}
    for (spp, seed), ref in zip(halves, refs, strict=True):
        parts = key_parts(scene, spp, seed, sampler)
        paths = half_files(name, seed)
        data = {"image": _exr_bytes(ref.image), "masks": _masks_bytes(ref)}
        files |= {paths[k]: data[k] for k in paths}
        records.append(
            {
                "key": key_of_parts(parts, ref.mitsuba_version, ref.variant),
                "parts": parts,
                "mitsuba_version": ref.mitsuba_version,
                "variant": ref.variant,
                "spp": int(ref.spp),
                "passes": int(ref.passes),
                "seconds": float(ref.seconds),
                "files": {k: [paths[k], hashlib.sha256(data[k]).hexdigest()] for k in paths},
            }
        )
    return {"halves": records}, files


def index_bytes(entries: dict[str, dict]) -> bytes:
    record = {
        "schema": SCHEMA,
        "schema_version": SCHEMA_VERSION,
        "tracer_version": tracer.__version__,
        "entries": dict(sorted(entries.items())),
    }
    return (json.dumps(record, indent=1, sort_keys=True) + "\n").encode()


class ReferenceStore:
    """A store folder opened for reading: its index, and the halves of each entry."""

    def __init__(self, path: str | Path, option: str = "--refs") -> None:
        self.path = Path(path)
        self.label = f"{option} {quote(self.path)}"
        self.entries = self._read_index()

    def _read_index(self) -> dict[str, dict]:
        index = self.path / STORE_FILE
        if not self.path.is_dir():
            raise UsageError(f"{self.label}: no such folder")
        try:
            record = json.loads(index.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise UsageError(
                f"{self.label}: no {STORE_FILE}; make one: tracer refs save DIR"
            ) from None
        except (OSError, ValueError) as err:
            raise UsageError(f"{quote(index)}: not a reference store index ({err})") from None
        if not isinstance(record, dict) or record.get("schema") != SCHEMA:
            raise UsageError(f"{quote(index)}: key 'schema': expected {SCHEMA!r}")
        if record.get("schema_version") != SCHEMA_VERSION:
            raise UsageError(f"{quote(index)}: key 'schema_version': expected {SCHEMA_VERSION}")
        entries = record.get("entries")
        if not isinstance(entries, dict):
            raise UsageError(f"{quote(index)}: key 'entries': expected an object")
        return entries

    def find(self, scene_path: str | Path) -> str | None:
        """The entry of the scene at `scene_path`: the longest name its path ends with."""
        parts = Path(scene_path).resolve().parts
        matches = [n for n in self.entries if parts[-len(Path(n).parts) :] == Path(n).parts]
        return max(matches, key=lambda n: len(Path(n).parts), default=None)

    def check(
        self, scene: tracer.Scene, halves: Sequence[tuple[int, int]], sampler: str
    ) -> str | None:
        """Why the store cannot stand for `scene`'s reference (missing, stale), or None."""
        name = self.find(scene.path)
        if name is None:
            return (
                f"{self.label}: {quote(scene.path)}: no entry; add it: tracer refs save DIR SCENE"
            )
        stored = self.entries[name].get("halves", [])
        if len(stored) != len(halves):
            count = f"{len(stored)} halves, conform reads {len(halves)}"
            return f"{self.label}: entry {quote(name)}: {count}"
        changes: list[str] = []
        for (spp, seed), half in zip(halves, stored, strict=True):
            now = key_parts(scene, spp, seed, sampler)
            for change in changed_parts(half.get("parts", {}), now):
                if change not in changes:
                    changes.append(change)
        if changes:
            return (
                f"{self.label}: entry {quote(name)} is stale for {quote(scene.path)}: "
                f"{'; '.join(changes)}; approve it again: tracer approve SCENE --refs DIR"
            )
        return None

    def read(self, scene: tracer.Scene) -> list[StoredReference]:
        """The halves of `scene`'s entry (after `check`), each file checked against its sha256."""
        name = self.find(scene.path)
        return [self.read_half(h) for h in self.entries[name]["halves"]]

    def _file(self, half: dict, kind: str) -> bytes:
        rel, digest = half["files"][kind]
        path = self.path / rel
        try:
            data = path.read_bytes()
        except OSError as err:
            raise UsageError(f"{quote(path)}: cannot read: {err.strerror or err}") from None
        if hashlib.sha256(data).hexdigest() != digest:
            raise UsageError(f"{quote(path)}: changed since the store recorded it (sha256)")
        return data

    def read_half(self, half: dict) -> StoredReference:
        import OpenEXR

        with OpenEXR.File(io.BytesIO(self._file(half, "image"))) as f:
            image = np.array(f.channels()["RGB"].pixels, dtype=np.float32)
        with np.load(io.BytesIO(self._file(half, "masks")), allow_pickle=False) as m:
            masks = {k: m[k] for k in MASKS}
        return StoredReference(
            image=image,
            **masks,
            variant=half["variant"],
            mitsuba_version=half["mitsuba_version"],
            spp=half["spp"],
            passes=half["passes"],
            seconds=half["seconds"],
        )


def read_existing(path: Path) -> dict[str, dict]:
    """The entries of the store at `path` when it has an index, else none (a new store)."""
    if not os.path.lexists(path / STORE_FILE):
        return {}
    return ReferenceStore(path, "refs").entries
