"""A whole population: scenes 0..count-1 of a seed, written to a folder with a manifest."""

from __future__ import annotations

import secrets
from collections.abc import Callable, Iterable
from pathlib import Path

from tracer.atomic import write_bytes_atomic

from .folder import MANIFEST, claim_folder, remove_stale, write_manifest
from .profiles import PROFILES
from .scene import GeneratedScene, generate_scene

# Drawn seeds are 63-bit: any such integer is a valid numpy SeedSequence entropy
# and fits a JSON number that JavaScript reads exactly only below 2^53, so the
# manifest also stores it as a string.
SEED_BITS = 63


def draw_seed() -> int:
    """A fresh seed from the operating system's randomness, for runs nobody tuned."""
    return secrets.randbits(SEED_BITS)


def write_scene(out: Path, scene: GeneratedScene) -> list[Path]:
    """Write a scene's meshes, then its TOML (so the scene never names a missing file)."""
    paths = [write_bytes_atomic(out / name, data) for name, data in scene.meshes.items()]
    paths.append(write_bytes_atomic(out / f"{scene.name}.toml", scene.toml.encode()))
    return paths


def generate(
    seed: int,
    count: int,
    profile: str,
    out: str | Path,
    indices: Iterable[int] | None = None,
    on_scene: Callable[[GeneratedScene], None] | None = None,
) -> list[Path]:
    """Write scenes `indices` (default 0..count-1) of (`seed`, `profile`) into `out`.

    Returns the scene files' paths. `out/scenes.json` lists seed, profile, count
    and per scene its file, features, primitive counts, triangles, lights,
    max_depth, size and spp. Raises `harness.errors.UsageError` when `out` is a
    non-empty folder this generator did not write.

    Examples
    --------
    >>> paths = generate(7, 3, "small", "/tmp/pop")  # doctest: +SKIP
    >>> [p.name for p in paths]
    ['scene-0000.toml', 'scene-0001.toml', 'scene-0002.toml']
    """
    if profile not in PROFILES:
        raise ValueError(f"unknown profile {profile!r}; expected one of {', '.join(PROFILES)}")
    out = Path(out)
    old = claim_folder(out)
    chosen = list(range(count) if indices is None else indices)
    head = {"seed": seed, "seed_text": str(seed), "profile": profile, "count": count}
    write_manifest(out, {**head, "complete": False, "scenes": []})
    records, written = [], []
    for index in chosen:
        scene = generate_scene(seed, index, profile)
        paths = write_scene(out, scene)
        written += paths
        records.append(scene.record)
        if on_scene:
            on_scene(scene)
    write_manifest(out, {**head, "complete": True, "scenes": records})
    remove_stale(out, old, {p.name for p in written} | {MANIFEST})
    return [p for p in written if p.suffix == ".toml"]
