"""A cache of reference renders on disk, outside git, safe for parallel workers.

An entry is one `.npz` file named by `reference.key.cache_key`: a sha256 over
everything that changes a reference image (the scene's bytes, mesh bytes and
model, spp, seed, sampler, the Mitsuba version and variant, and
`REFERENCE_CODE_VERSION`, a hash of this package's own source). Entries are
written to a temporary file in the cache folder and moved into place with
`os.replace`, so a reader sees a whole entry or none; two workers racing on one
key both write the same image and either wins. Each entry stores a sha256 of
its arrays and its metadata; a damaged entry is reported with a warning and
rendered again. A cache folder that is a file, unwritable or full is one line
naming `TRACER_CACHE_DIR` (an `OutputError`), checked before the render.

| setting            | meaning                                  | default                  |
|--------------------|------------------------------------------|--------------------------|
| `TRACER_CACHE_DIR` | environment variable: the cache folder    | `<repo>/.cache/reference`|
"""

from __future__ import annotations

import hashlib
import json
import os
import warnings
import zipfile
from dataclasses import fields
from pathlib import Path

import mitsuba as mi
import numpy as np

from reference.key import ENTRY_FORMAT, REFERENCE_CODE_VERSION, key_of_parts, key_parts
from reference.render import ReferenceRender, render_reference
from reference.variant import choose_variant
from tracer.atomic import atomic_path, check_writable
from tracer.scene import Scene

CACHE_ENV = "TRACER_CACHE_DIR"
_ARRAYS = ("image", "kinds", "shadowed", "reflected")
_PACKAGE = Path(__file__).resolve().parent
__all__ = ["ENTRY_FORMAT", "REFERENCE_CODE_VERSION", "cache_dir", "cache_key", "cached_reference"]


def cache_dir() -> Path:
    """The cache folder: `$TRACER_CACHE_DIR`, else `.cache/reference` in the checkout or cwd."""
    if os.environ.get(CACHE_ENV):
        return Path(os.environ[CACHE_ENV])
    root = _PACKAGE.parent
    base = root if (root / "pyproject.toml").exists() else Path.cwd()
    return base / ".cache" / "reference"


def cache_key(scene: Scene, spp: int, seed: int, sampler: str, variant: str) -> str:
    """The sha256 key of a reference render (hex), by the installed Mitsuba."""
    parts = key_parts(scene, spp, seed, sampler, REFERENCE_CODE_VERSION)
    return key_of_parts(parts, mi.__version__, variant)


def _checksum(arrays: dict[str, np.ndarray], meta: dict) -> str:
    """sha256 over the arrays and every metadata entry but the checksum itself."""
    digest = hashlib.sha256()
    for name in _ARRAYS:
        a = np.ascontiguousarray(arrays[name])
        digest.update(f"{name}|{a.dtype.str}|{a.shape}|".encode() + a.tobytes())
    covered = {k: v for k, v in meta.items() if k != "sha256"}
    digest.update(b"meta|" + json.dumps(covered, sort_keys=True).encode())
    return digest.hexdigest()


def _write(path: Path, ref: ReferenceRender) -> None:
    arrays = {name: getattr(ref, name) for name in _ARRAYS}
    meta = {f.name: getattr(ref, f.name) for f in fields(ref) if f.name not in _ARRAYS}
    meta["from_cache"] = False
    meta["sha256"] = _checksum(arrays, meta)
    with atomic_path(path, CACHE_ENV) as tmp, open(tmp, "wb") as handle:
        np.savez(handle, meta=np.array(json.dumps(meta)), **arrays)


class CorruptEntry(Exception):
    """A cache entry that cannot be read back whole."""


def _read(path: Path) -> ReferenceRender:
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {name: data[name] for name in _ARRAYS}
            meta = json.loads(str(data["meta"]))
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile) as exc:
        raise CorruptEntry(f"{type(exc).__name__}: {exc}") from exc
    if not isinstance(meta, dict) or meta.pop("sha256", None) != _checksum(arrays, meta):
        raise CorruptEntry("checksum mismatch")
    meta["from_cache"] = True
    return ReferenceRender(**arrays, **meta)


def cached_reference(
    scene: Scene,
    spp: int | None = None,
    seed: int = 0,
    sampler: str = "stratified",
    variant: str | None = None,
    refresh: bool = False,
) -> ReferenceRender:
    """`render_reference`, through the on-disk cache.

    Parameters
    ----------
    scene, spp, seed, sampler, variant
        As for `reference.render_reference`.
    refresh
        Render again and overwrite the entry even when it is cached.

    Returns
    -------
    ReferenceRender
        With `from_cache` True when it was read from disk.

    Examples
    --------
    >>> ref = cached_reference(scene, spp=64)  # doctest: +SKIP
    """
    variant = choose_variant(variant)
    spp = int(spp or scene.render.spp)
    path = cache_dir() / f"{cache_key(scene, spp, seed, sampler, variant)}.npz"
    if path.exists() and not refresh:
        try:
            return _read(path)
        except CorruptEntry as exc:
            warnings.warn(
                f"corrupt reference cache entry {path} ({exc}); rendering it again",
                RuntimeWarning,
                stacklevel=2,
            )
    check_writable(path, CACHE_ENV)  # a cache folder that cannot take it: before the render
    ref = render_reference(scene, spp, seed, sampler, variant)
    _write(path, ref)
    return ref
