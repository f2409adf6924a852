"""Each scene of a run gets an id: unique in the run, the same in every run of the same suite.

The id is the slug of the file name (lower-case letters, digits and dashes)
and the first `HASH_CHARS` hex digits of the SHA-256 of the scene's path
relative to the suite root, the deepest folder holding every scene of the run
(paths resolved first). `d1/scene.toml` and `d2/scene.toml`, or `a b.toml`,
`a-b.toml` and `A_B.toml`, share a slug but not a relative path; the root and
so the id do not depend on the working directory or where the checkout lies,
and a run of any scenes of one folder gives each the id of the whole folder's
run. The id names the scene's images, its HTML id and permalink, and its entry
in results.json. A scene named twice in one run gets `-2`, `-3`, ... on its
later copies.
"""

from __future__ import annotations

import hashlib
import os
import re
from collections.abc import Sequence
from pathlib import Path

# 8 hex digits: 32 bits, so two scenes of one slug in a suite of thousands
# collide with odds below one in a million (and a collision still gets a suffix).
HASH_CHARS = 8


def slug(path: str | Path) -> str:
    """A file name's stem as lower-case letters, digits and dashes ("scene" if none)."""
    return re.sub(r"[^a-z0-9]+", "-", Path(path).stem.lower()).strip("-") or "scene"


def suite_root(paths: Sequence[str | Path]) -> Path:
    """The deepest folder that holds every one of `paths` (resolved)."""
    folders = [str(Path(p).resolve().parent) for p in paths]
    return Path(os.path.commonpath(folders)) if folders else Path("/")


def scene_ids(paths: Sequence[str | Path]) -> list[str]:
    """The ids of a run's scenes, in the order of `paths`."""
    root = suite_root(paths)
    ids: list[str] = []
    seen: dict[str, int] = {}
    for p in paths:
        relative = Path(p).resolve().relative_to(root).as_posix()
        digest = hashlib.sha256(relative.encode("utf-8", "surrogateescape")).hexdigest()
        base = f"{slug(p)}-{digest[:HASH_CHARS]}"
        seen[base] = seen.get(base, 0) + 1
        ids.append(base if seen[base] == 1 else f"{base}-{seen[base]}")
    return ids
