"""A whole population: scenes 0..count-1 of a seed, written to a folder with a manifest."""

from __future__ import annotations

import secrets
from collections.abc import Callable, Iterable
from pathlib import Path

from tracer.atomic import quote
from tracer.errors import OutputError

from .folder import MANIFEST, WRITER, claim, manifest_bytes
from .profiles import PROFILES
from .scene import GeneratedScene, generate_scene

# Drawn seeds are 63-bit: any such integer is a valid numpy SeedSequence entropy
# and fits a JSON number that JavaScript reads exactly only below 2^53, so the
# manifest also stores it as a string.
SEED_BITS = 63


def draw_seed() -> int:
    """A fresh seed from the operating system's randomness, for runs nobody tuned."""
    return secrets.randbits(SEED_BITS)


def stage_scene(staging: Path, scene: GeneratedScene) -> dict[str, Path]:
    """Write a scene's meshes, then its TOML, into `staging`; name -> staged path."""
    files = {**scene.meshes, f"{scene.name}.toml": scene.toml.encode()}
    staged = {}
    for name, data in files.items():
        staged[name] = staging / name
        try:
            staged[name].write_bytes(data)
        except OSError as err:
            raise OutputError(
                f"--out {quote(staging.parent)}: cannot write: {err.strerror}"
            ) from None
    return staged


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
    max_depth, size and spp. Raises `harness.errors.UsageError` when `out` holds
    files no tracer command wrote (`harness.output_dir`); the files this
    generator wrote there before and did not write again are removed.

    Examples
    --------
    >>> paths = generate(7, 3, "small", "/tmp/pop")  # doctest: +SKIP
    >>> [p.name for p in paths]
    ['scene-0000.toml', 'scene-0001.toml', 'scene-0002.toml']
    """
    if profile not in PROFILES:
        raise ValueError(f"unknown profile {profile!r}; expected one of {', '.join(PROFILES)}")
    folder = claim(Path(out))
    chosen = list(range(count) if indices is None else indices)
    head = {"seed": seed, "seed_text": str(seed), "profile": profile, "count": count}
    records, staged = [], {}
    with folder.staging() as staging:
        for index in chosen:
            scene = generate_scene(seed, index, profile)
            staged.update(stage_scene(staging, scene))
            records.append(scene.record)
            if on_scene:
                on_scene(scene)
        index_file = staging / MANIFEST
        index_file.write_bytes(manifest_bytes({**head, "complete": True, "scenes": records}))
        staged[MANIFEST] = index_file  # last: it names the others
        folder.install(staged, WRITER)
    folder.remove_stale(WRITER, staged)
    return [folder.path / name for name in staged if name.endswith(".toml")]
