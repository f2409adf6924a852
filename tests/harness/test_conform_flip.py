"""FLIP in the conformance run: measured once per scene on the judged pair, in its
figures and results, and a gate only where the scene's `[gate]` sets `flip_max`.

Real conformance runs of the smallest suite scene (its references are cached).
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import pytest

import tracer
from harness.conform import SuiteResult, conform_scene
from harness.results import conform_record

SCENE = Path(__file__).parents[2] / "scenes" / "hard-far-from-origin.toml"


def _with_flip_max(scene: tracer.Scene, limit: float) -> tracer.Scene:
    """The same scene (same source, so the same cached reference) asking `flip_max`."""
    return dataclasses.replace(scene, gate=dataclasses.replace(scene.gate, flip_max=limit))


@pytest.fixture(scope="module")
def scene() -> tracer.Scene:
    return tracer.load_scene(SCENE)


@pytest.fixture(scope="module")
def plain(scene):
    return conform_scene(scene, keep_images=True)


def test_without_flip_max_flip_is_measured_and_gates_nothing(plain, scene):
    assert plain.passed, plain.failures
    assert plain.limits.flip_max is None
    assert 0.0 < plain.overall.flip < 0.05  # a correct tracer: small, but not zero
    assert not any("FLIP" in f for f in plain.failures)
    assert plain.images["flip"].shape == (scene.camera.height, scene.camera.width)
    assert plain.overall.flip == pytest.approx(float(plain.images["flip"].mean()), rel=1e-5)
    for v in plain.verdicts.values():
        assert math.isfinite(v.metrics.flip)


def test_a_tiny_flip_max_fails_with_one_line_naming_flip_value_and_gate(plain, scene):
    asked = conform_scene(_with_flip_max(scene, 1e-6))
    assert not asked.passed
    flip_lines = [f for f in asked.failures if "FLIP" in f]
    assert flip_lines == [f"image: FLIP mean {asked.overall.flip:.4f} exceeds the gate of 1e-06"]
    assert asked.failures == (*plain.failures, *flip_lines)  # nothing else changed
    assert asked.overall.flip == pytest.approx(plain.overall.flip)  # the same seeds


def test_a_flip_max_above_the_figure_passes(plain, scene):
    assert conform_scene(_with_flip_max(scene, 0.5)).passed


def test_results_json_holds_the_flip_figures_and_the_gate(plain):
    record = conform_record(SuiteResult([plain], seconds=1.0))
    s = record["scenes"][0]
    assert s["metrics"]["flip"] == plain.overall.flip
    assert s["gate"]["flip_max"] is None
    assert s["predicted"]["flip"] is None  # FLIP is measured on the judged pair only
    for name, v in s["feature_verdicts"].items():
        assert v["flip"] == plain.verdicts[name].metrics.flip
