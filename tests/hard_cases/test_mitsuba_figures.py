"""Mitsuba's column of every hard case against the figures measured with `MITSUBA_MEASURED`
(`harness.hardcases.expected`); skipped only where Mitsuba is not installed."""

from __future__ import annotations

import pytest

from harness.hardcases.expected import EXPECTED
from harness.hardcases.gates import check_record
from harness.hardcases.record import MITSUBA, TRACER


@pytest.fixture(scope="module")
def measured(run):
    if run.variant is None:
        pytest.skip("Mitsuba is not installed: its column was not measured")
    return {r.name: r for r in run.records}


def test_every_mitsuba_figure_is_as_measured(measured):
    problems = [
        line for r in measured.values() for line in check_record(r, EXPECTED[r.name], (MITSUBA,))
    ]
    assert problems == []


@pytest.mark.parametrize("fraction", ["1e-4", "1e-7"])
def test_mitsuba_loses_occluders_near_the_light(measured, fraction):
    """Its ShadowEpsilon drops an occluder closer to the light than ~9e-4 of the segment."""
    record = measured[f"occluder-near-light-{fraction}"]
    assert (record.figures[MITSUBA], record.figures[TRACER]) == (100.0, 0.0)
