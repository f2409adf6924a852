"""Bench history: every `tracer bench` keeps its record, per machine, across commits.

The layout follows asv's results folder (one folder per machine, one file per run):

    HISTORY/<machine>/<created>-<commit>.json   the bench's whole results record

`<machine>` is the CPU model and core count made a file name, so the runs of one
kind of CI machine share a folder while timings of different machines never mix;
`<commit>` is the tracer build's commit (`unknown` outside a checkout or wheel
stamp). HISTORY is `--history DIR`, else `$TRACER_BENCH_HISTORY`, else
`.cache/bench-history` in the current folder. Each machine folder is an output
folder of the tool's own (`harness.output_dir`): its manifest lists every record,
and a folder holding anything else is refused before the bench starts.
"""

from __future__ import annotations

import json
import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tracer.atomic import quote

from .bench_schema import read_bench
from .errors import UsageError
from .output_dir import MANIFEST, OutputFolder, claim_folder

HISTORY_ENV = "TRACER_BENCH_HISTORY"
DEFAULT_HISTORY = Path(".cache") / "bench-history"
WRITER = "tracer bench (history)"
_UNSAFE = re.compile(r"[^A-Za-z0-9._-]+")


def history_dir(explicit: str | Path | None) -> Path:
    """The history folder: `explicit`, else $TRACER_BENCH_HISTORY, else the default."""
    if explicit is not None:
        return Path(explicit)
    return Path(os.environ.get(HISTORY_ENV) or DEFAULT_HISTORY)


def machine_key(environment: dict[str, Any]) -> str:
    """A file name for the machine a record ran on: CPU model and core count."""
    m = environment.get("machine", {})
    raw = f"{m.get('cpu') or 'unknown-cpu'}-{m.get('cores') or 0}cores"
    return _UNSAFE.sub("-", raw).strip("-.")[:100] or "unknown-machine"


def record_name(record: dict[str, Any]) -> str:
    """`<created>-<commit>.json`: sorts by time, names the commit (`-2`, `-3` follow
    when one second saw several)."""
    created = re.sub(r"[^0-9T]", "", record["created"])[:15]  # 20261222T123456
    commit = (record["environment"].get("git_commit") or "unknown")[:12]
    return f"{created}-{_UNSAFE.sub('-', commit)}.json"


def claim_history(folder: Path, environment: dict[str, Any]) -> OutputFolder:
    """This machine's history folder, checked before the bench (UsageError if not ours)."""
    return claim_folder(folder / machine_key(environment), "--history")


def add_record(claimed: OutputFolder, record: dict[str, Any]) -> Path:
    """Write `record` into the claimed machine folder; its path."""
    name = record_name(record)
    n = 1
    while (claimed.path / name).exists():  # two benches within one second
        n += 1
        name = f"{record_name(record).removesuffix('.json')}-{n}.json"
    data = (json.dumps(record, indent=1, allow_nan=False) + "\n").encode()
    return claimed.write_files({name: data}, WRITER)[0]


@dataclass(frozen=True)
class Entry:
    """One stored record: where it is, and what it says."""

    path: Path
    record: dict[str, Any]

    @property
    def commit(self) -> str:
        return self.record["environment"].get("git_commit") or "unknown"

    @property
    def label(self) -> str:
        return f"{self.path}: commit {self.commit[:12]}, {self.record['created']}"


def machine_entries(folder: Path) -> list[Entry]:
    """The records of one machine folder, oldest first (each read as untrusted input)."""
    entries = [Entry(p, read_bench(p)) for p in folder.glob("*.json") if p.name != MANIFEST]
    return sorted(entries, key=lambda e: (e.record["created"], e.path.stat().st_mtime_ns))


def machines(history: Path) -> list[Path]:
    """The machine folders of a history folder."""
    if not history.is_dir():
        return []
    return sorted(p for p in history.iterdir() if p.is_dir())


def resolve(spec: str, history: Path) -> Entry:
    """A bench record named by a file path, or by a commit (prefix) found in the history
    (the latest record of it; UsageError when no machine or several machines hold it)."""
    path = Path(spec)
    if path.is_file():
        return Entry(path, read_bench(path))
    found = [
        e
        for m in machines(history)
        for e in machine_entries(m)
        if spec and e.commit.startswith(spec)
    ]
    if not found:
        raise UsageError(
            f"--compare {quote(spec)}: neither a bench JSON file nor a commit in the history"
            f" {quote(history)}"
        )
    where = {e.path.parent for e in found}
    if len(where) > 1:
        names = ", ".join(sorted(p.name for p in where))
        raise UsageError(f"--compare {quote(spec)}: recorded on several machines ({names})")
    return found[-1]
