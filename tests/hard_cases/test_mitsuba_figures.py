"""Mitsuba's figures, asserted only where they are stable: its ShadowEpsilon drops an
occluder that sits closer to the light than ~9e-4 of the segment."""

from __future__ import annotations

import pytest

from harness.hardcases import near_light
from harness.hardcases.record import MITSUBA, TRACER

pytest.importorskip("mitsuba")


@pytest.fixture(scope="module")
def occluders():
    try:
        return {f: near_light.occluder_near_light(f, mitsuba=True) for f in (1e-2, 1e-4, 1e-7)}
    except Exception as exc:  # no usable LLVM: the variant refuses, say why
        pytest.skip(f"Mitsuba unavailable: {exc}")


def test_mitsuba_keeps_occluders_far_from_the_light(occluders):
    assert occluders[1e-2].figures[MITSUBA] == 0.0


@pytest.mark.parametrize("fraction", [1e-4, 1e-7])
def test_mitsuba_loses_occluders_near_the_light(occluders, fraction):
    record = occluders[fraction]
    assert record.figures[MITSUBA] == 100.0
    assert record.figures[TRACER] == 0.0
