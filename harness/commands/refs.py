"""`tracer refs save DIR [SCENES...]` and `tracer refs diff OLD NEW`: the reference store.

`save` copies the references `tracer conform` reads (rendering, with Mitsuba, those
the cache lacks) into a store folder (`harness.reference_store`); `diff` says per
scene what differs between two stores: entries added or removed, the key parts and
Mitsuba that changed, and how many pixels of each image and mask differ.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from pathlib import Path

import numpy as np

import tracer
from tracer.atomic import quote

from ..conform import REFERENCE_SAMPLER, reference_halves, select_scenes
from ..errors import UsageError
from ..output_dir import claim_folder
from ..reference_store import (
    MASKS,
    STORE_FILE,
    WRITER,
    ReferenceStore,
    entry_files,
    index_bytes,
    read_existing,
)
from ..scene_files import scene_files
from ..scene_ids import suite_root
from ..suite import suite_dir

log = logging.getLogger("tracer.refs")


def scene_paths(scenes: Sequence[str | Path], suite: str | Path | None) -> list[Path]:
    """The scene files named (a folder: its *.toml and *.xml), else --suite DIR or the suite."""
    if suite is not None and scenes:
        raise UsageError("--suite: give scene files or --suite DIR, not both")
    named = list(scenes) or [suite if suite is not None else suite_dir()]
    try:
        return list(scene_files(named))
    except ValueError as err:
        raise UsageError(str(err)) from None


def entry_names(paths: Sequence[Path]) -> list[str]:
    """Each scene's entry name: its path under the deepest folder holding them all."""
    root = suite_root(paths)
    return [Path(p).resolve().relative_to(root).as_posix() for p in paths]


def render_halves(scene: tracer.Scene, refresh: bool = False) -> list:
    """The halves conform reads of `scene`, from the reference cache (rendered when missing)."""
    from reference import cached_reference

    return [
        cached_reference(scene, spp=spp, seed=seed, sampler=REFERENCE_SAMPLER, refresh=refresh)
        for spp, seed in reference_halves(scene)
    ]


def write_entries(folder, entries: dict[str, dict], files: dict[str, bytes]) -> None:
    """Install the entries' files, then the index that lists them (last: a reader sees them)."""
    folder.write_files(files, WRITER)
    folder.write_files({STORE_FILE: index_bytes(entries)}, WRITER)


def save(
    store: str | Path,
    scenes: Sequence[str | Path] = (),
    suite: str | Path | None = None,
    allow_outside: bool = False,
) -> list[str]:
    """Write the references of `scenes` (default: the suite) into the store; their names."""
    paths = scene_paths(scenes, suite)
    loaded = select_scenes(paths, allow_outside=allow_outside)  # BadInputs names each refused
    folder = claim_folder(store, "refs save")  # before any render
    entries = read_existing(folder.path)
    files: dict[str, bytes] = {}
    for name, scene in zip(entry_names(paths), loaded, strict=True):
        refs = render_halves(scene)
        record, data = entry_files(name, scene, reference_halves(scene), refs, REFERENCE_SAMPLER)
        entries[name], files = record, files | data
        how = "from the cache" if all(r.from_cache for r in refs) else "rendered"
        spp, mitsuba = sum(r.spp for r in refs), refs[0].mitsuba_version
        log.info(f"saved {name}: {len(refs)} halves, {spp} spp, Mitsuba {mitsuba} ({how})")
    write_entries(folder, entries, files)
    print(f"store {quote(folder.path)}: {len(entries)} entries")
    return list(entries)


def _array_change(what: str, a: np.ndarray, b: np.ndarray) -> str | None:
    if a.shape != b.shape:
        return f"{what}: shape {a.shape} -> {b.shape}"
    differ = a != b if a.ndim == 2 else (a != b).any(axis=-1)
    if not differ.any():
        return None
    line = f"{what}: {int(differ.sum())} of {differ.size} pixels differ"
    if a.dtype.kind == "f":
        line += f", max |difference| {float(np.abs(a.astype(np.float64) - b).max()):.3g}"
    return line


def half_lines(i: int, a: dict, b: dict, ra, rb) -> list[str]:
    """What differs in half `i` from record `a` (arrays `ra`) to `b` (`rb`)."""
    from reference.key import changed_parts

    lines = [f"half {i}: {c}" for c in changed_parts(a["parts"], b["parts"])]
    for field in ("mitsuba_version", "variant"):
        if a[field] != b[field]:
            lines.append(f"half {i}: {field} {a[field]} -> {b[field]}")
    for what in ("image", *MASKS):
        change = _array_change(what, getattr(ra, what), getattr(rb, what))
        if change:
            lines.append(f"half {i}: {change}")
    return lines


def half_changes(old: ReferenceStore, new: ReferenceStore, name: str) -> list[str]:
    """What differs in one entry between two stores: settings, Mitsuba, images and masks."""
    pairs = zip(old.entries[name]["halves"], new.entries[name]["halves"], strict=False)
    lines = []
    for i, (a, b) in enumerate(pairs):
        lines += half_lines(i, a, b, old.read_half(a), new.read_half(b))
    return lines


def diff(old: str | Path, new: str | Path) -> bool:
    """Print per scene what changed from store `old` to store `new`; True when anything did."""
    a, b = ReferenceStore(old, "refs diff"), ReferenceStore(new, "refs diff")
    changed = False
    for name in sorted(set(a.entries) | set(b.entries)):
        if name not in b.entries or name not in a.entries:
            print(f"{name}: {'removed' if name not in b.entries else 'added'}")
            changed = True
            continue
        lines = half_changes(a, b, name)
        changed = changed or bool(lines)
        print(f"{name}: " + ("unchanged" if not lines else f"{len(lines)} changes"))
        for line in lines:
            print(f"  {line}")
    return changed
