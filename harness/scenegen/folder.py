"""The output folder of a generated population and its manifest, `scenes.json`.

A folder is written only when it is new, empty, or holds a manifest of this
generator; anything else could be someone's files, so it is refused. The
manifest is written first (marked incomplete) and again at the end, so an
interrupted run leaves a folder the next run recognises and rewrites.
"""

from __future__ import annotations

import json
from pathlib import Path

from harness.errors import UsageError
from tracer.atomic import write_bytes_atomic

MANIFEST = "scenes.json"
GENERATOR = "harness.scenegen"
MANIFEST_VERSION = 1
# Every file the generator writes besides the manifest starts so (scene.scene_name).
SCENE_PREFIX = "scene-"


def claim_folder(out: Path) -> list[str]:
    """Make `out` ready to write; the files an earlier run of this generator listed there.

    Raises `UsageError` (one line naming --out) for a non-empty folder that this
    generator did not write, or a path that is not a folder.
    """
    old = check_folder(out)
    out.mkdir(parents=True, exist_ok=True)
    return old


def check_folder(out: Path) -> list[str]:
    """What `claim_folder` checks, creating nothing."""
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out {out}: exists and is not a folder")
    if not out.exists() or not any(out.iterdir()):
        return []
    try:
        old = json.loads((out / MANIFEST).read_text(encoding="utf-8"))
        if old.get("generator") != GENERATOR:
            raise ValueError
        listed = [f for s in old.get("scenes", []) for f in [s["file"], *s.get("meshes", [])]]
        # An interrupted run listed nothing yet; its files follow the scene names.
        return sorted({*listed, *(p.name for p in out.glob(f"{SCENE_PREFIX}*"))})
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        raise UsageError(
            f"--out {out}: folder is not empty and was not written by {GENERATOR} "
            f"(no {MANIFEST} of it); choose an empty or new folder"
        ) from None


def write_manifest(out: Path, manifest: dict) -> Path:
    body = {"generator": GENERATOR, "version": MANIFEST_VERSION, **manifest}
    return write_bytes_atomic(out / MANIFEST, (json.dumps(body, indent=1) + "\n").encode())


def remove_stale(out: Path, old: list[str], kept: set[str]) -> None:
    """Remove the files an earlier run listed that this run did not write again."""
    for name in old:
        if name not in kept and "/" not in name and name != MANIFEST:
            (out / name).unlink(missing_ok=True)
