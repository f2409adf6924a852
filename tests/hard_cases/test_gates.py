"""Every column of every hard case is gated: its expected figure, or range, with a reason."""

from __future__ import annotations

import dataclasses

import pytest

from harness.hardcases import Run
from harness.hardcases import __main__ as hardcases_main
from harness.hardcases.expected import EXPECTED, MITSUBA_MEASURED
from harness.hardcases.gates import WITHIN_CASE_TOLERANCE, check, check_record
from harness.hardcases.record import COLUMNS, MITSUBA, TRACER


def test_every_case_has_an_entry_in_every_column(records):
    assert list(EXPECTED) == list(records)  # the same cases, in table order
    for name, row in EXPECTED.items():
        assert tuple(row) == COLUMNS, name
        assert all(e.reason for e in row.values()), name
        assert row[TRACER] is WITHIN_CASE_TOLERANCE, name


def test_every_figure_is_as_expected(run):
    """Every column the session measured (Mitsuba's where it runs)."""
    assert check(run) == []


# The columns every session measures (Mitsuba's only where it runs: see conftest).
MEASURED = tuple(c for c in COLUMNS if c != MITSUBA)


def _check(record):
    return check_record(record, EXPECTED[record.name], MEASURED)


def _with(record, column, value):
    return dataclasses.replace(record, figures={**record.figures, column: value})


def test_one_ray_more_in_a_textbook_mode_fails(records):
    record = records["far-sphere-1e4"]
    wrong = _with(record, "tutorial", record.figures["tutorial"] + 100.0 / record.samples)
    (line,) = _check(wrong)
    assert line.startswith("far-sphere-1e4 [tutorial] = 54.175, expected exactly 54.15 (")


@pytest.mark.parametrize("column", ["tutorial-skip-self", "robust-epsilon"])
def test_an_offset_mode_going_wrong_fails(records, column):
    record = records["self-shadow-sphere-at-1e5"]
    (line,) = _check(_with(record, column, 0.025))
    assert f"[{column}] = 0.025, expected exactly 0.0" in line


def test_a_figure_where_none_is_expected_fails(records):
    record = records["far-sphere-1e3"]
    (line,) = _check(_with(record, "robust-epsilon", 0.0))
    assert "[robust-epsilon] = 0.0, expected no figure" in line


def test_the_tracer_outside_its_case_tolerance_fails(records):
    record = records["huge-sphere-2^20"]
    (line,) = _check(_with(record, TRACER, 2 * record.tolerance))
    assert f"expected in [0.0, {record.tolerance!r}]" in line


def test_nan_is_never_expected(records):
    record = records["plane-grazing-1e-7"]
    assert _check(_with(record, "tutorial", float("nan")))


def test_an_unknown_case_fails(records):
    record = dataclasses.replace(records["far-sphere-1e3"], name="new-case")
    assert "no expected figures" in check(Run((record,), None, None))[0]


def test_another_mitsuba_fails_as_a_whole(records):
    record = records["far-sphere-1e3"]
    run = Run((_with(record, MITSUBA, 0.0),), "0.0.0", MITSUBA_MEASURED[1])
    assert "Mitsuba 0.0.0" in check(run)[0]


def test_the_command_exits_1_naming_case_column_figure_and_range(records, monkeypatch, capsys):
    wrong = _with(records["quad-shared-diagonal"], "tutorial", 465.0)
    monkeypatch.setattr(hardcases_main, "run_all", lambda **kw: Run((wrong,), None, None))
    assert hardcases_main.main(["--no-mitsuba"]) == 1
    out = capsys.readouterr().out
    assert "out of range: quad-shared-diagonal [tutorial] = 465.0, expected exactly 466.0" in out
    assert "gates: 1 figures out of range" in out
