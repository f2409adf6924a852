"""Every gate can fail: each planted fault makes the suite fail, naming the feature.

The correct tracer passing the same suite is tests/test_conformance.py.
"""

from pathlib import Path

import pytest

import tracer
from harness.conform import conform, select_scenes

SCENES = Path(__file__).parents[2] / "scenes"

# fault -> the feature whose gate must catch it
EXPECTED = {
    "flip-winding": "triangle",
    "no-inverse-square": "point-light",
    "half-pixel-camera": "camera",
    "shadow-ignores-sphere": "shadow",
    "shadow-ignores-plane": "shadow",
    "shadow-ignores-cylinder-infinite": "shadow",
    "shadow-ignores-cylinder-finite": "shadow",
    "shadow-ignores-triangle": "shadow",
    "wrong-cylinder-axis": "cylinder-infinite",
    "unmirrored-reflection": "reflection",
    "lights-2pct-bright": "point-light",
}


def test_every_fault_has_an_expectation():
    assert set(EXPECTED) == {f for f in tracer.FAULTS if f != "shadow-ignores-mesh"}


@pytest.fixture(scope="module")
def suite_scenes():
    return select_scenes([SCENES])


@pytest.mark.slow
@pytest.mark.parametrize("fault", sorted(EXPECTED))
def test_fault_fails_the_suite_and_names_the_feature(fault, suite_scenes):
    feature = EXPECTED[fault]
    # The scenes that declare the feature: the rest cannot name it.
    scenes = [s for s in suite_scenes if feature in s.info.features]
    suite = conform(scenes, faults=[fault])
    assert not suite.passed, f"{fault} went unnoticed"
    assert suite.faults == (fault,)
    verdicts = suite.feature_verdicts()
    assert not verdicts[feature]["passed"], f"{fault} did not fail feature {feature}"
