"""The report's inputs besides the conformance run: only the files named on the command line.

`tracer conform --report DIR --bench FILE --hard-cases FILE --mutation FILE
--bench-history DIR` shows a `tracer bench --json` record, a `python -m
harness.hardcases --json` table, a `python -m harness.mutation --json` record and
the benches of a bench history folder (`harness.bench_history`);
nothing is picked up from DIR. Each file is read as untrusted input before any
scene renders, so a bad one costs one line and exit 2, not a run. A section
whose file is not named says "not run".
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .bench_schema import read_bench
from .hardcases.table import read_table


@dataclass(frozen=True)
class ReportInputs:
    """The checked records (None: not named) and the files they came from."""

    bench: dict[str, Any] | None = None
    hard_cases: dict[str, Any] | None = None
    mutation: dict[str, Any] | None = None
    bench_history: list[dict[str, Any]] | None = None  # harness.history_plot.read_history
    files: tuple[Path, ...] = ()


def read_report_inputs(
    bench: str | Path | None = None,
    hard_cases: str | Path | None = None,
    mutation: str | Path | None = None,
    bench_history: str | Path | None = None,
) -> ReportInputs:
    """Read and check the named files.

    Raises
    ------
    tracer.SceneError
        A file is unreadable, too large, not JSON or not of its schema.
    """
    from .history_plot import read_history
    from .mutation.record_shape import read_record

    named = [Path(p) for p in (bench, hard_cases, mutation) if p is not None]
    return ReportInputs(
        bench=read_bench(bench) if bench is not None else None,
        hard_cases=read_table(hard_cases) if hard_cases is not None else None,
        mutation=read_record(mutation) if mutation is not None else None,
        bench_history=_history(bench_history, read_history),
        files=tuple(named),
    )


def _history(folder: str | Path | None, read) -> list[dict[str, Any]] | None:
    """The history's plots; a named folder that is absent is bad input, not "not run"."""
    if folder is None:
        return None
    from .errors import UsageError

    if not Path(folder).is_dir():
        raise UsageError(f"--bench-history {folder}: no such folder (tracer bench --history DIR)")
    return read(Path(folder))
