"""The oracle arbitrates a failed verdict inside the feature's mask, by the verdict's tests.

Mitsuba is not needed: the side that is wrong is the tracer with a planted
fault (lights 2% too bright), standing in for either renderer.
"""

import pytest

import tracer
from harness import arbiter
from harness.arbiter import Arbitration, arbitrate, verdict
from harness.conform import tracer_estimate

SCENE = """
[scene]
title = "A sphere on a floor"
features = ["sphere", "plane", "point-light", "shadow"]

[camera]
position = [0, 1.5, -4]
look_at = [0, 0.5, 0]
fov = 50
width = 32
height = 24

[render]
spp = 16

[materials.floor]
color = [0.7, 0.7, 0.7]

[materials.ball]
color = [0.3, 0.6, 0.8]

[[lights]]
position = [2, 4, -2]
color = [1.0, 0.9, 0.8]
intensity = 30.0

[[objects]]
type = "plane"
normal = [0, 1, 0]
d = 0.0
material = "floor"

[[objects]]
type = "sphere"
center = [0, 0.6, 0]
radius = 0.6
material = "ball"
"""
BRIGHT = ("lights-2pct-bright",)


@pytest.fixture
def scene(tmp_path):
    path = tmp_path / "ball.toml"
    path.write_text(SCENE)
    return tracer.load_scene(path)


def _tracer_as_reference(faults):
    def estimate(scene, halves, *args, **kwargs):
        return tracer_estimate(scene, 64, faults=faults)[0], {}

    return estimate


def test_the_oracle_sides_with_the_tracer_when_the_reference_is_wrong(scene, monkeypatch):
    monkeypatch.setattr(arbiter, "reference_estimate", _tracer_as_reference(BRIGHT))
    [a] = arbitrate(scene, {16: ["point-light", "shadow"]}, oracle_spps=(16,))
    assert a.tracer_failures == ()
    assert any(f.startswith("point-light: bias +2.") for f in a.reference_failures)
    assert a.sides_with == "tracer"
    assert verdict([a]) == "tracer"


def test_the_oracle_sides_with_the_reference_when_the_tracer_is_wrong(scene, monkeypatch):
    monkeypatch.setattr(arbiter, "reference_estimate", _tracer_as_reference(()))

    def faulted(scene, spp=None, *args, **kwargs):
        return tracer_estimate(scene, spp, faults=BRIGHT)

    monkeypatch.setattr(arbiter, "tracer_estimate", faulted)
    [a] = arbitrate(scene, {16: ["point-light"]}, oracle_spps=(16,))
    assert a.reference_failures == ()
    assert a.tracer_failures and a.sides_with == "reference"


def test_two_correct_sides_leave_the_failure_undecided(scene, monkeypatch):
    monkeypatch.setattr(arbiter, "reference_estimate", _tracer_as_reference(()))
    [a] = arbitrate(scene, {16: ["image", "sphere"]}, oracle_spps=(16,))
    assert (a.tracer_failures, a.reference_failures) == ((), ())
    assert a.sides_with == "undecided"


def test_a_scene_sides_with_the_tracer_only_when_every_spp_does():
    tracer_side = Arbitration(16, ("shadow",), (), ("shadow: bias",))
    undecided = Arbitration(64, ("shadow",), (), ())
    assert verdict([tracer_side, tracer_side]) == "tracer"
    assert verdict([tracer_side, undecided]) == "mixed: tracer, undecided"
    assert Arbitration(16, ("x",), (), (), in_scope=False).sides_with == "out of scope"
    assert Arbitration(16, ("x",), ("x: bias",), ("x: bias",)).sides_with == "neither"


def test_a_costly_scene_is_not_escalated_past_the_oracles_budget(scene, monkeypatch):
    monkeypatch.setattr(arbiter, "reference_estimate", _tracer_as_reference(()))
    asked = []
    real = arbiter.render_oracle

    def counted(scene, spp, seed):
        asked.append(spp)
        return real(scene, spp=spp, seed=seed)

    monkeypatch.setattr(arbiter, "render_oracle", counted)
    [a] = arbitrate(scene, {16: ["sphere"]}, oracle_spps=(4, 16))
    assert a.sides_with == "undecided" and asked == [4, 4, 16, 16]  # undecided: one step up
    asked.clear()
    monkeypatch.setattr(arbiter, "ORACLE_WORK_MAX", arbiter.oracle_work(scene, 16) - 1)
    [a] = arbitrate(scene, {16: ["sphere"]}, oracle_spps=(4, 16))
    assert a.sides_with == "undecided" and asked == [4, 4]  # the step past the budget: none
