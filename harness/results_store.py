"""A results store: each judged scene's result and images in a folder, as it finishes.

`tracer conform --store DIR` writes, for every scene it judges,
``DIR/scenes/<key>.npz`` (its images: both renders and the three maps, float32)
and then ``DIR/scenes/<key>.json`` (the whole result, `harness.scene_result_json`,
with the run's environment), each through the claimed folder's manifest
(`harness.output_dir`: written to a temporary name, renamed, recorded; a folder
holding files no tracer command wrote is refused). An entry counts once its
record is there. The parent keeps no images: the report reads each scene's
back when it draws that scene.

The key digests everything the result depends on: the scene's bytes and ``-D``
parameters, its spp, the planted faults, the reference's settings (spp, variant,
the reference store) and the tracer's version and commit. A run that finds its
scene's key already stored takes that result instead of rendering: a sweep that
stopped resumes where it was. `tracer report STORE... -o DIR` builds the report
from stores alone, merging the shards of one suite (`--shard I/N`).
"""

from __future__ import annotations

import dataclasses
import hashlib
import io
import json
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

import tracer
from tracer.atomic import quote

from .build_info import build_commit
from .conform import REFERENCE_SPP, SceneResult
from .errors import UsageError
from .output_dir import OutputFolder, claim_folder
from .scene_result_json import result_from_json, result_json

# The name a store's files carry in its manifest.
STORE_WRITER = "tracer conform --store"
# Bump when an entry's layout changes: older entries then fail to load, naming the store.
ENTRY_FORMAT = 1
IMAGE_NAMES = ("tracer", "reference", "delta_e", "ssim", "flip")


def scene_key(
    scene: tracer.Scene,
    faults: Sequence[str] = (),
    variant: str | None = None,
    refs: str | Path | None = None,
) -> str:
    """The store key of `scene`'s result under these settings (hex, 24 characters)."""
    what = {
        "format": ENTRY_FORMAT,
        "source": hashlib.sha256(scene.source).hexdigest(),
        "parameters": sorted(scene.parameters),
        "path": str(scene.path),
        "spp": scene.render.spp,
        "faults": sorted(faults),
        "reference": [REFERENCE_SPP, variant, None if refs is None else str(refs)],
        "tracer": [tracer.__version__, build_commit()],
    }
    return hashlib.sha256(json.dumps(what, sort_keys=True).encode()).hexdigest()[:24]


class StoredImages(Mapping):
    """A stored scene's images, read from its .npz when first asked for."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self._loaded: dict[str, np.ndarray] | None = None

    def _images(self) -> dict[str, np.ndarray]:
        if self._loaded is None:
            try:
                with np.load(self.path, allow_pickle=False) as data:
                    self._loaded = {name: data[name] for name in data.files}
            except (OSError, ValueError) as err:
                raise UsageError(
                    f"{quote(self.path)}: not a stored scene's images ({err})"
                ) from None
        return self._loaded

    def __getitem__(self, name: str) -> np.ndarray:
        return self._images()[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._images())

    def __len__(self) -> int:
        return len(self._images())


def _npz_bytes(images: Mapping[str, np.ndarray]) -> bytes:
    buffer = io.BytesIO()
    np.savez(buffer, **{n: np.asarray(images[n], np.float32) for n in IMAGE_NAMES if n in images})
    return buffer.getvalue()


class ResultsStore:
    """A store folder, claimed for writing (`open`) or read as it is (`read`)."""

    def __init__(self, path: Path, folder: OutputFolder | None = None) -> None:
        self.path, self.folder = path, folder

    @classmethod
    def open(cls, path: str | Path, option: str = "--store") -> ResultsStore:
        """Claim `path` for writing (created when absent); UsageError when it is not ours."""
        return cls(Path(path), claim_folder(path, option))

    @classmethod
    def read(cls, path: str | Path) -> ResultsStore:
        path = Path(path)
        if not (path / "scenes").is_dir():
            raise UsageError(f"{quote(path)}: not a results store (no scenes/ folder in it)")
        return cls(path)

    def _entry(self, key: str, suffix: str) -> Path:
        return self.path / "scenes" / f"{key}{suffix}"

    def has(self, key: str) -> bool:
        return self._entry(key, ".json").is_file()

    def put(self, key: str, result: SceneResult, environment: dict[str, Any]) -> SceneResult:
        """Store `result` under `key`; returns it with its images read back from the store."""
        assert self.folder is not None, "a store opened for reading"
        record = {"format": ENTRY_FORMAT, "key": key, "environment": environment}
        record["result"] = result_json(result)
        data = json.dumps(record, indent=1, allow_nan=False).encode()
        self.folder.write_files(
            {f"scenes/{key}.npz": _npz_bytes(result.images), f"scenes/{key}.json": data},
            STORE_WRITER,
        )
        return dataclasses.replace(result, images=StoredImages(self._entry(key, ".npz")))

    def get(self, key: str) -> tuple[SceneResult, dict[str, Any]]:
        """The stored result under `key` (images read when used) and its run's environment."""
        path = self._entry(key, ".json")
        try:
            record = json.loads(path.read_text())
            if record.get("format") != ENTRY_FORMAT:
                raise ValueError(f"entry format {record.get('format')!r}, not {ENTRY_FORMAT}")
            result = result_from_json(record["result"], StoredImages(self._entry(key, ".npz")))
        except (OSError, ValueError, KeyError, TypeError) as err:
            raise UsageError(f"{quote(path)}: not a stored scene result ({err})") from None
        return result, record["environment"]

    def written(self, key: str) -> float:
        """When the entry under `key` was stored (its record's modification time)."""
        return self._entry(key, ".json").stat().st_mtime

    def keys(self) -> list[str]:
        """Every complete entry's key, in name order."""
        return sorted(p.stem for p in (self.path / "scenes").glob("*.json"))
