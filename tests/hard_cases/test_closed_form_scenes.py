"""Scenes where Mitsuba is known to be wrong: the tracer's image against the closed form.

scenes/hard-occluder-near-light.toml: Mitsuba loses the occluder (its gate says
why); here the tracer must draw the shadow disk exactly black and light every
other uniform pixel as the model (docs/scene-format.md) says (`closed_form`).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

import tracer
from harness.hardcases.closed_form import closed_form_image

SCENE = Path(__file__).parents[2] / "scenes" / "hard-occluder-near-light.toml"
# Uniform pixels: the tracer's 16 jittered strata and the closed form's 8 x 8
# grid integrate the same smooth irradiance, which varies up to ~5% across a
# pixel near the light's foot; the two quadratures differ by up to 0.73%.
PIXEL_REL = 2e-2
# On average they agree to ~1e-4: a light 1% too bright is 1e-2, far outside.
MEAN_REL = 2e-3
# The disk must be large, or the test would not see a lost occluder.
MIN_SHADOWED_PIXELS = 1000


@pytest.fixture(scope="module")
def scene():
    return tracer.load_scene(SCENE)


@pytest.fixture(scope="module")
def truth(scene):
    return closed_form_image(scene)


def _check(image: np.ndarray, truth) -> list[str]:
    """What an image gets wrong against the closed form (empty when right)."""
    problems = []
    if truth.shadowed.sum() < MIN_SHADOWED_PIXELS:
        problems.append(f"only {truth.shadowed.sum()} fully shadowed pixels")
    if np.abs(image[truth.shadowed]).max(initial=0) != 0:
        problems.append("a fully shadowed pixel is not black")
    lit = truth.uniform & ~truth.shadowed
    rel = np.abs(image[lit] - truth.image[lit]) / truth.image[lit]
    if rel.max() > PIXEL_REL:
        problems.append(f"lit pixel off by {rel.max():.3g} > {PIXEL_REL}")
    if rel.mean() > MEAN_REL:
        problems.append(f"lit pixels off by {rel.mean():.3g} on average > {MEAN_REL}")
    return problems


def test_gate_records_the_divergence(scene):
    assert scene.gate.reason and "ShadowEpsilon" in scene.gate.reason
    assert "shadow" not in scene.info.features  # Mitsuba's shadow mask would be empty


def test_tracer_matches_the_closed_form(scene, truth):
    assert _check(tracer.render(scene).image, truth) == []


def test_check_fails_without_the_occluder(scene, truth):
    """Mitsuba's answer (no occluder) must fail the same check."""
    lost = dataclasses.replace(scene, objects=scene.objects[:1])
    assert any("not black" in p for p in _check(tracer.render(lost).image, truth))


def test_check_fails_for_a_brighter_light(scene, truth):
    image = tracer.render(scene).image * 1.01
    assert any("on average" in p for p in _check(image, truth))
