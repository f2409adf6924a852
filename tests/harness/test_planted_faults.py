"""Every gate can fail: each planted fault makes the suite fail, naming the feature.

The correct tracer passing the same suite is tests/test_conformance.py.
"""

from pathlib import Path

import pytest

import tracer
from harness.conform import conform, select_scenes
from harness.fault_catch import FAULT_FEATURE, summary, trials

SCENES = Path(__file__).parents[2] / "scenes"


def test_every_fault_has_an_expectation():
    assert set(FAULT_FEATURE) == set(tracer.FAULTS)


@pytest.fixture(scope="module")
def suite_scenes():
    return select_scenes([SCENES])


@pytest.mark.slow
@pytest.mark.parametrize("fault", sorted(FAULT_FEATURE))
def test_fault_fails_the_suite_and_names_the_feature(fault, suite_scenes):
    feature = FAULT_FEATURE[fault]
    # The scenes that declare the feature: the rest cannot name it.
    scenes = [s for s in suite_scenes if feature in s.info.features]
    suite = conform(scenes, faults=[fault])
    assert not suite.passed, f"{fault} went unnoticed"
    assert suite.faults == (fault,)
    verdicts = suite.feature_verdicts()
    assert not verdicts[feature]["passed"], f"{fault} did not fail feature {feature}"


# One scene per fault at low spp: the verdict must catch the fault on each scene
# it changes, at 16 spp as at the suite's 256 (the whole grid is
# `python -m harness.fault_catch --spp 16 64 256`).
LOW_SPP_SCENES = {
    "flip-winding": "triangle-front.toml",
    "no-inverse-square": "sphere-one-light.toml",
    "half-pixel-camera": "camera-roll-portrait.toml",
    "shadow-ignores-sphere": "shadows-every-kind.toml",
    "shadow-ignores-mesh": "mesh-icosphere.toml",
    "wrong-cylinder-axis": "cylinder-y.toml",
    "unmirrored-reflection": "mirror-sphere.toml",
    "lights-2pct-bright": "multi-light-coloured.toml",
}


@pytest.mark.slow
@pytest.mark.parametrize("fault", sorted(LOW_SPP_SCENES))
def test_fault_is_caught_at_16_spp(fault):
    scene = tracer.load_scene(SCENES / LOW_SPP_SCENES[fault])
    results = trials([scene], spps=(16,), faults=(fault,))
    assert results and results[0].affected, f"{fault} does not change {scene.path.name}"
    assert results[0].caught, summary(results)
