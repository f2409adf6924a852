"""Check the suite's renders against the digest file, or approve them into it."""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import tracer
from harness.errors import UsageError

from .grid import REDUCED_SIDE, scene_key, suite_scenes
from .library import (
    Digests,
    EntryChange,
    Library,
    approve_hint,
    differences,
    load,
    note_lines,
    save,
)
from .run import Disagreement, ModeResult, render_scene

# The note kept in the file lists this many changed entries (the update prints them all):
# a change of every entry would otherwise add hundreds of lines to a file of digests.
APPROVAL_LINES = 100


@dataclass
class Scan:
    """A run over scenes: each scene x image mode's digest, the variants that disagreed."""

    digests: Digests = field(default_factory=dict)
    disagreements: list[tuple[str, str, Disagreement]] = field(default_factory=list)
    renders: int = 0
    seconds: float = 0.0


def long_side(full: bool) -> int | None:
    """The size a run renders at: each scene's own (full), else `REDUCED_SIDE`."""
    return None if full else REDUCED_SIDE


def scan(
    paths: Sequence[Path],
    full: bool = False,
    faults: Sequence[str] = (),
    on_scene: Callable[[str, dict[str, ModeResult], float], None] | None = None,
) -> Scan:
    """Render `paths` in every image mode and variant."""
    out = Scan()
    start = time.perf_counter()
    for path in paths:
        key, t0 = scene_key(path), time.perf_counter()
        results = render_scene(path, long_side(full), faults=faults)
        out.digests[key] = {m: r.digest for m, r in results.items()}
        for mode, r in results.items():
            out.renders += len(r.variants)
            out.disagreements += [(key, mode, d) for d in r.disagreements]
        if on_scene:
            on_scene(key, results, time.perf_counter() - t0)
    out.seconds = time.perf_counter() - start
    return out


def select_scenes(names: Sequence[str]) -> tuple[Path, ...]:
    """The suite's scenes, or those named (by file name or path); UsageError for others."""
    suite = suite_scenes()
    if not names:
        return suite
    chosen = []
    for name in names:
        match = [p for p in suite if name in (p.name, p.stem, scene_key(p))]
        if not match:
            raise UsageError(f"--scene: '{name}' is not a suite scene")
        chosen += match
    return tuple(chosen)


def disagreement_lines(s: Scan) -> list[str]:
    """One line per variant that changed the bytes: a bug, never something to approve."""
    return [
        f"{scene} {mode}: {d.describe()} (must not change the bytes: a bug, not an approval)"
        for scene, mode, d in s.disagreements
    ]


def check_lines(s: Scan, library: Library, full: bool) -> list[str]:
    """What failed: disagreeing variants, and entries that differ from the file."""
    lines = disagreement_lines(s)
    if library.long_side != long_side(full) and library.digests:
        lines.append(f"digest file is for long side {library.long_side}, run was {long_side(full)}")
    changes = differences(library.digests, s.digests, set(s.digests))
    lines += [c.describe() for c in changes if c.kind != "removed"]
    if changes:
        lines.append(approve_hint(full))
    return lines


def pending(s: Scan, path: Path, full: bool, partial: bool) -> tuple[list[EntryChange], Digests]:
    """What approving `s` would change in the file at `path`, and the digests it would hold.

    A partial run (some scenes) keeps the other scenes' entries. Raises UsageError
    when variants disagree: a bug to fix first, never something to approve.
    """
    if s.disagreements:
        raise UsageError("variants disagree (see above): fix the bug before approving digests")
    old = load(path)
    if old.long_side != long_side(full):
        old = Library(long_side(full))  # another size: every entry is new
    new = dict(old.digests) if partial else {}
    new.update(s.digests)
    return differences(old.digests, new), new


def approved_library(
    changes: list[EntryChange], digests: Digests, full: bool, reason: str
) -> Library | None:
    """The digest file's content holding `digests`, with the note of `changes` and `reason`.

    None when nothing changed; UsageError when something did and no reason is given."""
    if not changes:
        return None
    if not reason.strip():
        raise UsageError(f"--reason: {len(changes)} digests changed (above); say why they may")
    lines = note_lines(changes)
    if len(lines) > APPROVAL_LINES:
        lines = lines[:APPROVAL_LINES] + [f"and {len(lines) - APPROVAL_LINES} more"]
    approval = {"reason": reason, "changes": lines}
    return Library(long_side(full), digests, approval, tracer.__version__)


def approve(
    changes: list[EntryChange], digests: Digests, path: Path, full: bool, reason: str
) -> Path | None:
    """Write `approved_library` to `path`; None when nothing changed."""
    library = approved_library(changes, digests, full, reason)
    return None if library is None else save(library, path)


def update(
    s: Scan, path: Path, full: bool, reason: str, partial: bool
) -> tuple[list[EntryChange], Path | None]:
    """`pending` then `approve`: the changes, and the path written (None: nothing changed)."""
    changes, digests = pending(s, path, full, partial)
    return changes, approve(changes, digests, path, full, reason)
