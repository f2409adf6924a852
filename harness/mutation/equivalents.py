"""Mutants judged equivalent, one reason each (`equivalents.toml` beside this file).

Only these leave the score's denominator, and only while they show no effect: an
entry whose mutant changes any digest (suite, generated scenes) or hard-case figure
is an error, as is a key that no longer names a mutation site (the line moved on).
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from pathlib import Path

FILE = Path(__file__).with_name("equivalents.toml")


@dataclass(frozen=True)
class Equivalent:
    key: str
    reason: str


def load(path: Path = FILE) -> dict[str, Equivalent]:
    """The judged equivalents by key; ValueError naming the entry when one is malformed."""
    if not path.exists():
        return {}
    data = tomllib.loads(path.read_text())
    out = {}
    for i, entry in enumerate(data.get("equivalent", [])):
        key, reason = entry.get("key"), entry.get("reason")
        if not isinstance(key, str) or not isinstance(reason, str) or not reason.strip():
            raise ValueError(f"{path}: equivalent[{i}]: needs a key and a reason")
        out[key] = Equivalent(key, reason.strip())
    return out


def stale(equivalents: dict[str, Equivalent], keys: set[str]) -> list[str]:
    """The equivalents whose key names no mutant of today's sources."""
    return sorted(k for k in equivalents if k not in keys)
