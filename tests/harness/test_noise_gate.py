"""The noise-aware verdict (harness.noise_gate, harness.gates) on synthetic estimates.

Each test draws two Monte Carlo-like estimates of one known image, with the
replicas the conformance run makes, and checks what the rule says of them.
"""

import math

import numpy as np
import pytest

from harness.gates import Limits
from harness.metrics import Metrics, compare_images
from harness.noise_gate import (
    BIAS_REL_MAX,
    FAMILY_SIZE,
    FAMILY_WISE_ALPHA,
    halves_replica,
    measure_bias,
    measure_excess,
    predicted_maps,
    sidak_z,
    tracer_replica,
)

SHAPE = (48, 64, 3)


def _truth() -> np.ndarray:
    y, x = np.mgrid[0 : SHAPE[0], 0 : SHAPE[1]]
    base = 0.2 + 0.5 * (x / SHAPE[1])[..., None] * np.array([1.0, 0.8, 0.6])
    return np.broadcast_to(base, SHAPE) * (1 + 0.1 * (y % 2))[..., None]


def _estimates(rng, sigma_t, sigma_r, scale=1.0, pairs=False):
    """A tracer render pair (judged, second seed) and a reference's two halves."""
    truth = _truth()
    a = truth * scale + rng.normal(0, sigma_t, SHAPE)
    b = truth * scale + rng.normal(0, sigma_t, SHAPE)
    # each half carries twice the variance of their mean
    r1 = truth + rng.normal(0, sigma_r * math.sqrt(2), SHAPE)
    r2 = truth + rng.normal(0, sigma_r * math.sqrt(2), SHAPE)
    ref = (r1 + r2) / 2
    noise = tracer_replica(a, b) + halves_replica(r1, r2)
    return (a, ref, (a, b), (r1, r2)) if pairs else (a, ref, noise)


def test_sidak_critical_value_matches_the_family_wise_level():
    per_test = 1 - (1 - FAMILY_WISE_ALPHA) ** (1 / FAMILY_SIZE)
    z = sidak_z()
    assert math.erfc(z / math.sqrt(2)) == pytest.approx(per_test, rel=1e-6)
    assert 5.5 < z < 6.0  # 1e-4 over 10,000 tests: about 1e-8 each


def test_z_is_standard_normal_when_channels_share_their_error():
    # A pixel's channels come from the same samples: grey noise, one error per
    # pixel. Over independent draws, z must spread as N(0, 1), not sqrt(3) wider.
    rng = np.random.default_rng(8)
    truth = _truth()

    def grey(sigma):
        return rng.normal(0, sigma, SHAPE[:2])[..., None].repeat(3, axis=2)

    zs = [measure_bias(truth + grey(0.01), truth, grey(0.01)).z for _ in range(300)]
    assert np.std(zs) == pytest.approx(1.0, abs=0.15)


def test_replicas_carry_the_estimates_variance():
    rng = np.random.default_rng(1)
    a, ref, noise = _estimates(rng, 0.02, 0.01)
    # the replica's variance is sigma_t^2 + sigma_r^2
    assert noise.var() == pytest.approx(0.02**2 + 0.01**2, rel=0.05)


@pytest.mark.parametrize("seed", range(20))
def test_unbiased_estimates_pass_at_any_noise(seed):
    rng = np.random.default_rng(seed)
    for sigma in (0.001, 0.02, 0.2):
        a, ref, noise = _estimates(rng, sigma, sigma / 2)
        bias = measure_bias(a, ref, noise)
        assert not bias.failed, (sigma, bias)
        assert abs(bias.z) < 5


def test_two_percent_brighter_fails_even_when_noisy():
    rng = np.random.default_rng(2)
    a, ref, noise = _estimates(rng, 0.05, 0.02, scale=1.02)
    bias = measure_bias(a, ref, noise)
    assert bias.failed
    assert bias.relative == pytest.approx(0.02, abs=0.003)


def test_a_bias_under_the_limit_passes_however_significant():
    rng = np.random.default_rng(3)
    a, ref, noise = _estimates(rng, 1e-5, 1e-5, scale=1 + BIAS_REL_MAX / 2)
    bias = measure_bias(a, ref, noise)
    assert abs(bias.z) > 100
    assert not bias.failed


def test_a_large_bias_drowned_in_noise_is_not_significant():
    rng = np.random.default_rng(4)
    a, ref, noise = _estimates(rng, 5.0, 5.0, scale=1.02)
    bias = measure_bias(a, ref, noise, mask=np.zeros(SHAPE[:2], bool) | (np.arange(64) < 4))
    assert not bias.failed


def test_a_mask_restricts_the_bias_to_its_pixels():
    rng = np.random.default_rng(5)
    a, ref, noise = _estimates(rng, 0.001, 0.001)
    mask = np.zeros(SHAPE[:2], bool)
    mask[:, :8] = True
    a[mask] *= 1.05
    assert measure_bias(a, ref, noise, mask).failed
    assert not measure_bias(a, ref, noise, ~mask).failed


def test_an_empty_mask_has_no_bias():
    a, ref, noise = _estimates(np.random.default_rng(6), 0.01, 0.01)
    bias = measure_bias(a, ref, noise, np.zeros(SHAPE[:2], bool))
    assert math.isnan(bias.relative) and not bias.failed


def test_prediction_is_never_below_the_noise_and_at_most_sqrt2_above():
    # Gaussian noise: the pair of renders reads sqrt(2) of one render's gap.
    rng = np.random.default_rng(7)
    a, ref, tracer_pair, halves = _estimates(rng, 0.006, 0.0005, pairs=True)
    observed = compare_images(a, ref).metrics()
    predicted = predicted_maps(tracer_pair, halves).metrics()
    assert observed.delta_e_mean > 0.2  # far above the fixed 0.05 gate
    assert observed.delta_e_mean < predicted.delta_e_mean < 1.5 * observed.delta_e_mean
    assert 1 - observed.ssim < 1 - predicted.ssim
    maps = compare_images(a, ref), predicted_maps(tracer_pair, halves)
    assert not measure_excess(maps[0].delta_e, maps[1].delta_e, 0.05).failed
    assert Limits().failures(observed) != []  # the fixed gate cries wolf


def test_prediction_holds_where_few_samples_make_pixels_jump():
    # Two-valued noise (an edge seen by a few strata): a pixel reads the truth
    # plus or minus one sample's share. Scaling the pair's gap by 1/sqrt(2)
    # would read low here; the pair itself does not.
    rng = np.random.default_rng(9)
    truth = _truth()
    step = 0.06

    def render():
        return truth + step * (rng.integers(0, 2, SHAPE[:2]) - 0.5)[..., None]

    a, b = render(), render()
    observed, predicted = compare_images(a, truth), predicted_maps((a, b), (truth, truth))
    assert predicted.metrics().delta_e_mean >= 0.95 * observed.metrics().delta_e_mean
    assert predicted.metrics().delta_e_mean / np.sqrt(2) < 0.8 * observed.metrics().delta_e_mean
    assert not measure_excess(observed.delta_e, predicted.delta_e, 0.05).failed


def test_an_excess_beyond_the_margin_fails_only_when_significant():
    rng = np.random.default_rng(10)
    predicted = rng.uniform(0.2, 0.6, 4000)
    noisy = predicted + rng.normal(0, 0.5, 4000)
    shifted = noisy + 0.2
    assert not measure_excess(noisy, predicted, 0.05).failed
    assert measure_excess(shifted, predicted, 0.05).failed
    # the same shift over 40 pixels is within what their noise explains
    assert not measure_excess(shifted[:40], predicted[:40], 0.05).failed
    # without noise, any excess beyond the margin fails
    assert measure_excess(predicted + 0.06, predicted, 0.05).failed
    assert not measure_excess(predicted + 0.04, predicted, 0.05).failed


def test_fixed_limits_judge_two_images_of_unknown_noise():
    limits = Limits()
    assert limits.failures(Metrics(100, 0.9995, 0.04, 0.9, 2.0)) == []
    failures = limits.failures(Metrics(100, 0.998, 0.06, 1.1, 2.0))
    assert [f.split()[0] for f in failures] == ["SSIM", "Delta", "Delta"]
