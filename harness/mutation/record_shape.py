"""The mutation run's JSON (`run.py`) as the report reads it: untrusted, schema-checked."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..json_input import read_json_input
from ..json_shape import Const, Int, ListOf, MapOf, Num, Obj, Str, nullable
from .run import SCHEMA, SCHEMA_VERSION

MUTANT_SHAPE = Obj(
    {
        "key": Str(),
        "file": Str(),
        "line": Int(),
        "function": Str(),
        "operator": Str(),
        "original": Str(),
        "replacement": Str(),
        "text": Str(),
        "status": Str(),
        "stage": Str(),
        "reason": Str(),
        "changed": ListOf(Str()),
        "build_seconds": Num(),
        "seconds": Num(),
    }
)
RECORD_SHAPE = Obj(
    {
        "schema": Const(SCHEMA),
        "schema_version": Const(SCHEMA_VERSION),
        "seed": Int(),
        "count": Int(),
        "sites": Int(),
        "generated_seed": Int(),
        "machine": Str(),
        "tally": MapOf(Int()),
        "score": nullable(Num()),
        "wilson_lower_95": nullable(Num()),
        "baseline_seconds": MapOf(Num()),
        "seconds": Num(),
        "mutants": ListOf(MUTANT_SHAPE),
    }
)


def read_record(path: str | Path) -> dict[str, Any]:
    """A record `python -m harness.mutation --json` wrote; SceneError naming the key if not."""
    return read_json_input(path, RECORD_SHAPE)
