"""The hard-case table: JSON (schema `whitted-hard-cases`, version 1) and plain text."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from ..json_input import read_json_input
from ..json_shape import Bool, Const, Either, Int, ListOf, MapOf, Null, Num, Obj, Str, nullable
from ..output_file import OutputFile, claim_file
from .record import COLUMNS, CaseRecord
from .registry import Run

SCHEMA = "whitted-hard-cases"
SCHEMA_VERSION = 1

# One case as `CaseRecord.to_json` writes it; a non-finite figure is a word.
_FIGURE = Either(Num(), Null(), Const("nan"), Const("inf"), Const("-inf"))
CASE_SHAPE = Obj(
    {
        "name": Str(),
        "setup": Str(),
        "truth": Str(),
        "metric": Str(),
        "unit": Str(),
        "figures": MapOf(_FIGURE),
        "tolerance": Num(),
        "tolerance_reason": Str(),
        "samples": Int(),
        "excluded": Int(),
        "notes": ListOf(Str()),
        "tracer_passes": Bool(),
    }
)
# The whole file as `table_record` writes it (schema and version first: they are checked first).
TABLE_SHAPE = Obj(
    {
        "schema": Const(SCHEMA),
        "schema_version": Const(SCHEMA_VERSION),
        "mitsuba_version": nullable(Str()),
        "variant": nullable(Str()),
        "columns": ListOf(Str()),
        "cases": ListOf(CASE_SHAPE),
    }
)


def table_record(run: Run) -> dict[str, Any]:
    """The JSON object of a run."""
    return {
        "schema": SCHEMA,
        "schema_version": SCHEMA_VERSION,
        "mitsuba_version": run.mitsuba_version,
        "variant": run.variant,
        "columns": list(COLUMNS),
        "cases": [r.to_json() for r in run.records],
    }


# The name the table carries in an output folder's manifest.
TABLE_WRITER = "python -m harness.hardcases --json"


def write_table(run: Run, out: str | Path | OutputFile) -> Path:
    """Write the run's JSON to `out` atomically (whole or not at all).

    `out` is a path or an output claimed before the run (`harness.output_file`):
    it may replace only a file the tool wrote, and it is recorded in its
    folder's manifest, so a report folder stays claimable after it.
    """
    if not isinstance(out, OutputFile):
        out = claim_file(out, "--json", TABLE_WRITER)
    text = json.dumps(table_record(run), indent=2, allow_nan=False) + "\n"
    return out.write_bytes(text.encode())


def read_table(path: str | Path) -> dict[str, Any]:
    """A table `write_table` wrote, read as untrusted input (`harness.json_input`).

    Raises
    ------
    tracer.SceneError
        The file is not such a table; the message names the key.
    """
    return read_json_input(path, TABLE_SHAPE)


def _cell(value: float | None) -> str:
    if value is None:
        return "-"
    if not math.isfinite(value):
        return "nan" if math.isnan(value) else "inf"
    if value == 0 or 1e-2 <= abs(value) < 1e6:
        return f"{value:.4g}"
    return f"{value:.2e}"


def format_row(record: CaseRecord) -> str:
    """One line of the text table."""
    cells = "".join(f"{_cell(record.figures.get(c)):>20}" for c in COLUMNS)
    verdict = "ok" if record.tracer_passes else "FAIL"
    return f"{record.name:<36}{cells}  {verdict:<5}{record.unit}"


def format_header() -> str:
    """The text table's header line."""
    return f"{'case':<36}" + "".join(f"{c:>20}" for c in COLUMNS) + "  tracer unit"


def format_table(run: Run) -> str:
    """The whole run as a text table, with the Mitsuba version it was measured with."""
    lines = [format_header(), *map(format_row, run.records)]
    who = f"Mitsuba {run.mitsuba_version} ({run.variant})" if run.variant else "Mitsuba skipped"
    failed = [r.name for r in run.records if not r.tracer_passes]
    lines.append(
        f"{who}; tracer fails {len(failed)} of {len(run.records)} cases"
        + (f": {', '.join(failed)}" if failed else "")
    )
    return "\n".join(lines)
