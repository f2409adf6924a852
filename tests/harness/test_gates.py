"""Gates: the fixed limits' verdict on figures, and a scene's overrides over the defaults."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from harness.gates import (
    DEFAULT_DELTA_E_MEAN_MAX,
    DEFAULT_DELTA_E_P99_MAX,
    DEFAULT_SSIM_MIN,
    Limits,
    limits_for,
)
from harness.metrics import Metrics
from harness.noise_gate import BIAS_REL_MAX
from tracer.scene import Gate

# Figures well inside every default limit.
GOOD = Metrics(pixels=100, ssim=0.9999, delta_e_mean=0.01, delta_e_p99=0.5, delta_e_max=3.0)
LIMITS = ("ssim_min", "delta_e_mean_max", "delta_e_p99_max", "bias_max", "flip_max")


def test_figures_inside_the_limits_pass_and_each_limit_itself_passes():
    assert Limits().failures(GOOD) == []
    edge = Metrics(100, DEFAULT_SSIM_MIN, DEFAULT_DELTA_E_MEAN_MAX, DEFAULT_DELTA_E_P99_MAX, 9.0)
    assert Limits().failures(edge) == []


@pytest.mark.parametrize(
    "figure, value, phrase",
    [
        ("ssim", 0.998, "SSIM 0.99800 < 0.999"),
        ("delta_e_mean", 0.06, "Delta E mean 0.0600 > 0.05"),
        ("delta_e_p99", 1.5, "Delta E p99 1.500 > 1.0"),
    ],
)
def test_each_limit_broken_alone_is_named_alone(figure, value, phrase):
    assert Limits().failures(replace(GOOD, **{figure: value})) == [phrase]


def test_every_broken_limit_is_named_in_turn_against_the_limits_given():
    limits = Limits(ssim_min=0.5, delta_e_mean_max=0.001, delta_e_p99_max=0.1)
    bad = Metrics(100, 0.4, 0.002, 0.2, 1.0)
    assert limits.failures(bad) == [
        "SSIM 0.40000 < 0.5",
        "Delta E mean 0.0020 > 0.001",
        "Delta E p99 0.200 > 0.1",
    ]
    assert limits.failures(GOOD) == ["Delta E mean 0.0100 > 0.001", "Delta E p99 0.500 > 0.1"]


def test_nan_figures_fail_and_no_pixels_is_a_failure_of_its_own():
    # A NaN compares false with everything: it must break the limit, not slip past it.
    assert Limits().failures(replace(GOOD, ssim=math.nan)) == ["SSIM nan < 0.999"]
    assert Limits().failures(replace(GOOD, delta_e_p99=math.nan)) == ["Delta E p99 nan > 1.0"]
    assert Limits().failures(replace(GOOD, delta_e_mean=math.nan)) == ["no pixels to compare"]
    assert Limits().failures(replace(GOOD, pixels=0)) == ["no pixels to compare"]


def test_a_scene_without_overrides_gets_the_suite_defaults():
    limits = limits_for(Gate())
    assert limits == Limits()
    assert (limits.ssim_min, limits.delta_e_mean_max, limits.delta_e_p99_max) == (
        DEFAULT_SSIM_MIN,
        DEFAULT_DELTA_E_MEAN_MAX,
        DEFAULT_DELTA_E_P99_MAX,
    )
    assert limits.bias_max == BIAS_REL_MAX and limits.reason is None
    assert limits.flip_max is None  # no FLIP gate unless the scene asks


@pytest.mark.parametrize("limit", LIMITS)
@pytest.mark.parametrize("value", [0.0, 0.25])  # zero is an override too, not "unset"
def test_each_override_replaces_its_own_default_only(limit, value):
    limits = limits_for(Gate(**{limit: value}, exposure=2.0, reason="why"))
    assert limits == replace(Limits(), **{limit: value}, reason="why")


def test_as_dict_holds_every_limit_and_the_reason():
    assert Limits(reason="r").as_dict() == {
        "ssim_min": DEFAULT_SSIM_MIN,
        "delta_e_mean_max": DEFAULT_DELTA_E_MEAN_MAX,
        "delta_e_p99_max": DEFAULT_DELTA_E_P99_MAX,
        "bias_max": BIAS_REL_MAX,
        "flip_max": None,
        "reason": "r",
    }
