"""The JSON table: schema, one object per case, written whole."""

from __future__ import annotations

import json
import math

from harness.hardcases import Run, table_record, write_table
from harness.hardcases.record import COLUMNS, CaseRecord, power_label
from harness.hardcases.table import SCHEMA, format_table

KEYS = {"name", "setup", "truth", "metric", "unit", "figures", "tracer_passes"}


def _run() -> Run:
    ok = CaseRecord("a", "s", "t", "m", "u", {"tracer": 0.0, "tutorial": 5.0, "mitsuba": None})
    bad = CaseRecord("b", "s", "t", "m", "u", {"tracer": math.nan, "tutorial": math.inf})
    return Run((ok, bad), "3.9.1", "llvm_ad_rgb")


def test_schema_and_verdicts(tmp_path):
    path = write_table(_run(), tmp_path / "hard.json")
    doc = json.loads(path.read_text())
    assert doc["schema"] == SCHEMA and doc["schema_version"] == 1
    assert (doc["mitsuba_version"], doc["variant"]) == ("3.9.1", "llvm_ad_rgb")
    assert all(KEYS <= set(c) for c in doc["cases"])
    assert [c["tracer_passes"] for c in doc["cases"]] == [True, False]
    assert doc["cases"][1]["figures"] == {"tracer": "nan", "tutorial": "inf"}
    assert not list(tmp_path.glob("*.tmp*"))


def test_table_text_names_the_failures():
    text = format_table(_run())
    assert all(c in text.splitlines()[0] for c in COLUMNS)
    assert "tracer fails 1 of 2 cases: b" in text


def test_records_round_trip_through_json(records):
    doc = json.loads(json.dumps(table_record(Run(tuple(records.values()), None, None))))
    assert len(doc["cases"]) == len(records) >= 12


def test_power_label():
    assert (power_label(1e4), power_label(1e-6), power_label(0.0)) == ("1e4", "1e-6", "0")
