"""The committed digest file: read, compare, and rewrite it on approval.

Layout (JSON, one entry per line so a diff names the scene and mode)::

    {"format": 1, "tracer_version": ..., "long_side": 64 or null, "spps": [9, 25], ...,
     "approval": {"reason": ..., "changes": [...]},
     "digests": {"scenes/blend.toml": {"robust/plain/9spp": {"digest": ..., ...}, ...}, ...}}

`approval` is the note of the last update that changed anything: each changed
scene and mode with its arrays and pixels, and the reason given.
"""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass, field
from pathlib import Path

import tracer
from tracer.atomic import quote, write_bytes_atomic

from ..errors import UsageError
from .digest import ARRAYS, DIGEST_HEX, Change, RenderDigest, compare
from .grid import REPO, SPPS, THREADS, box_tests, image_modes

FORMAT = 1
GOLDEN_DIR = REPO / "tests" / "golden"
CI_FILE = GOLDEN_DIR / "digests.json"
FULL_FILE = GOLDEN_DIR / "digests-full.json"
APPROVE_HINT = (
    "if the change is meant, approve it: python -m harness.digests --update{full} --reason TEXT "
    "(or python -m pytest tests/golden --update-digests --digest-reason TEXT), and commit the "
    "file with the printed note"
)

Digests = dict[str, dict[str, RenderDigest]]  # scene -> image mode -> digest


def grid_digest(digests: Digests) -> str:
    """One digest over every entry (scene, mode, digest): the figure a commit can quote."""
    h = hashlib.sha256()
    for scene, modes in sorted(digests.items()):
        for mode, d in modes.items():
            h.update(f"{scene} {mode} {d.digest}\n".encode())
    return h.hexdigest()[:DIGEST_HEX]


def default_file(full: bool) -> Path:
    """The CI file (reduced size) or the full one (each scene at its own size)."""
    return FULL_FILE if full else CI_FILE


def approve_hint(full: bool) -> str:
    return APPROVE_HINT.format(full=" --full" if full else "")


@dataclass
class Library:
    """The digest file's content."""

    long_side: int | None
    digests: Digests = field(default_factory=dict)
    approval: dict = field(default_factory=dict)
    tracer_version: str = tracer.__version__

    def to_text(self) -> str:
        head = {
            "format": FORMAT,
            "tracer_version": self.tracer_version,
            "long_side": self.long_side,
            "spps": list(SPPS),
            "threads": list(THREADS),
            "box_tests": list(box_tests()),
            "image_modes": [m.name for m in image_modes()],
            "arrays": list(ARRAYS),
            "grid_digest": grid_digest(self.digests),
            "approval": self.approval,
        }
        lines = [json.dumps(head, indent=1)[:-2] + ',\n "digests": {']
        scenes = []
        for scene, modes in sorted(self.digests.items()):
            entries = [
                f"  {json.dumps(m)}: {json.dumps(d.to_json(), separators=(',', ':'))}"
                for m, d in modes.items()
            ]
            scenes.append(f" {json.dumps(scene)}: {{\n" + ",\n".join(entries) + "\n }")
        lines.append(",\n".join(scenes))
        lines.append("}}\n")
        return "\n".join(lines)


# The keys every digest file holds: --update replaces only a file that has them.
LIBRARY_KEYS = ("format", "tracer_version", "long_side", "digests")


def _read_library(path: Path) -> dict:
    """The JSON of a digest file; UsageError (one line) when `path` is no such file.

    The file is committed and moves between machines, so no manifest can vouch
    for it: its own format marks it as the tool's to read and to rewrite.
    """
    not_ours = (
        f"--file {quote(path)}: not a digest file of harness.digests (a JSON object with"
        f" {', '.join(LIBRARY_KEYS)}, format {FORMAT}); remove it or choose another name"
    )
    try:
        if not path.is_file() or path.is_symlink():
            raise ValueError
        data = json.loads(path.read_text(encoding="utf-8"))
        if not isinstance(data, dict) or not all(k in data for k in LIBRARY_KEYS):
            raise ValueError
        if data["format"] != FORMAT or not isinstance(data["digests"], dict):
            raise ValueError
    except (OSError, ValueError):
        raise UsageError(not_ours) from None
    return data


def check_library(path: Path) -> None:
    """UsageError unless `path` is absent or a digest file (checked before an update)."""
    if os.path.lexists(path):
        _read_library(path)


def load(path: Path) -> Library:
    """The digest file at `path`; an empty library where there is none yet."""
    if not os.path.lexists(path):
        return Library(long_side=None)
    data = _read_library(path)
    digests = {
        scene: {m: RenderDigest.from_json(d) for m, d in modes.items()}
        for scene, modes in data["digests"].items()
    }
    return Library(data["long_side"], digests, data.get("approval", {}), data["tracer_version"])


def save(library: Library, path: Path) -> Path:
    """Write `library` to `path` (atomically)."""
    return write_bytes_atomic(path, library.to_text().encode())


@dataclass(frozen=True)
class EntryChange:
    """One scene x image mode whose digest differs from (or is missing in) the file."""

    scene: str
    mode: str
    change: Change | None  # None: the entry is new, or gone from the suite
    kind: str = "changed"  # "changed", "new" or "removed"

    def describe(self) -> str:
        what = self.change.describe() if self.change else f"entry {self.kind}"
        return f"{self.scene} {self.mode}: {what}"


def differences(
    approved: Digests, now: Digests, scenes: set[str] | None = None
) -> list[EntryChange]:
    """Every entry of `now` that differs from `approved`, and approved ones now gone.

    With `scenes`, only those scenes are compared (a partial run)."""
    out = []
    for scene in sorted(set(approved) | set(now)):
        if scenes is not None and scene not in scenes:
            continue
        old, new = approved.get(scene, {}), now.get(scene, {})
        for mode in list(new) + [m for m in old if m not in new]:
            if mode not in old:
                out.append(EntryChange(scene, mode, None, "new"))
            elif mode not in new:
                out.append(EntryChange(scene, mode, None, "removed"))
            elif change := compare(old[mode], new[mode]):
                out.append(EntryChange(scene, mode, change))
    return out


def note_lines(changes: list[EntryChange]) -> list[str]:
    """The approval note: each changed entry on its line; new and removed ones per scene."""
    lines = [c.describe() for c in changes if c.kind == "changed"]
    for kind in ("new", "removed"):
        by_scene: dict[str, int] = {}
        for c in changes:
            if c.kind == kind:
                by_scene[c.scene] = by_scene.get(c.scene, 0) + 1
        lines += [f"{scene}: {n} modes {kind}" for scene, n in by_scene.items()]
    return lines
