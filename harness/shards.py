"""`--shard I/N`: a deterministic part of a suite, so a CI matrix of N jobs covers it once.

The scenes are put in the order of their ids' hashes (`harness.scene_ids`: the
SHA-256 of each path relative to the suite root, the same on every machine and in
every checkout), and shard I takes every N-th from the I-th on. The N shards are
disjoint, cover the suite, and differ in size by one scene at most.
"""

from __future__ import annotations

import re
from collections.abc import Sequence

import tracer

from .errors import UsageError
from .scene_ids import scene_ids

_SHARD = re.compile(r"(\d{1,6})/(\d{1,6})")


def parse_shard(text: str) -> tuple[int, int]:
    """``I/N`` with 1 <= I <= N; UsageError naming the option otherwise."""
    match = _SHARD.fullmatch(text.strip())
    if match is None or not 1 <= int(match[1]) <= int(match[2]):
        raise UsageError(f"--shard: expected I/N with 1 <= I <= N (e.g. 2/4), got {text!r}")
    return int(match[1]), int(match[2])


def select_shard(scenes: Sequence[tracer.Scene], index: int, count: int) -> list[tracer.Scene]:
    """Shard `index` of `count` (1-based) of `scenes`, in their given order."""
    ids = scene_ids([s.path for s in scenes])
    by_hash = sorted(range(len(scenes)), key=lambda k: ids[k].rsplit("-", 1)[-1] + ids[k])
    chosen = set(by_hash[index - 1 :: count])
    return [s for k, s in enumerate(scenes) if k in chosen]
