"""Verdicts that know the noise: what two unbiased estimates of one image may differ by.

Both renderers are Monte Carlo estimates of the same pixel integrals, so their
images differ even when both are right, and by more at low spp. Each side
therefore brings, beside its image, a *noise replica*: an image of zero mean
with the same per-pixel distribution as its own error.

- The tracer renders the scene twice with independent seeds, A (the image
  judged) and B; ``(A - B) / sqrt(2)`` has exactly A's noise distribution.
- The reference is the mean of two independent halves R1 and R2;
  ``(R1 - R2) / 2`` has exactly the noise distribution of their mean.

Two tests then judge a feature inside its mask:

1. Bias. The mean relative bias ``sum(T - R) / sum(R)`` (all channels, over
   the mask's pixels where a surface is seen: the background is the same
   constant in both images and would only dilute the surfaces' bias) fails
   when it exceeds `BIAS_REL_MAX` *and* is significant: its z-score, against
   the variance that the replicas estimate (the sum of their squares), passes
   the two-sided critical value of a family-wise level `FAMILY_WISE_ALPHA`
   over `FAMILY_SIZE` tests (Sidak). Pixels are independent (each pixel's
   random numbers are its own), so the variance of the sum is the sum of the
   pixels' variances; a pixel's three channels come from the same samples, so
   its variance is that of its channels' sum. A 2% light shows as a 2% bias
   over every lit pixel: far more sensitive than any per-pixel test.
2. What noise cannot explain. The *predicted* Delta E (`predicted_maps`) is
   what the tracer's two renders show against each other (with the
   reference's replica added), which is never less on average than what one
   render shows against the truth. The feature fails when its mean Delta E
   exceeds the predicted mean by more than the scene's margin (0.05 by
   default, `harness.gates`) and the excess is significant at the same
   family-wise level (`measure_excess`: a small mask's mean moves with its
   few pixels). At the suite's 256 spp the prediction is small and the
   margin is close to the old fixed gate; at 16 spp it widens by what the
   noise adds.

SSIM and Delta E p99 stay the figures people read, shown with their
predictions beside them; they are no verdict here, since neither has a
standard error a verdict could trust on a small mask (SSIM's windows tie
neighbouring pixels together; a p99 of 50 pixels is their largest).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from statistics import NormalDist

import numpy as np

from .metrics import ComparisonMaps, clipped_fraction, delta_e_map, ssim_map

# A bias is a failure only above a quarter of the smallest planted brightness
# fault (lights 2% too bright): smaller systematic differences, such as a
# reference's own floor, are below what the suite claims to resolve.
BIAS_REL_MAX = 0.005
# The chance that a correct run of a whole family of tests raises any false alarm.
FAMILY_WISE_ALPHA = 1e-4
# Tests in one family: features per scene times scenes, for suites and sweeps of
# up to a thousand scenes. Fixed, so a scene's verdict does not depend on which
# other scenes ran beside it (shards and resumed sweeps give the same verdicts).
FAMILY_SIZE = 10_000
# Radiance per pixel and channel below which a mask counts as dark: a relative
# bias is measured against at least this much, so a black mask cannot turn a
# noise-level absolute difference into a huge relative one.
DARK_RADIANCE = 1e-4


def sidak_z() -> float:
    """The two-sided critical |z| of one test at the family-wise level (Sidak)."""
    per_test = 1.0 - (1.0 - FAMILY_WISE_ALPHA) ** (1.0 / FAMILY_SIZE)
    return NormalDist().inv_cdf(1.0 - per_test / 2.0)


@dataclass(frozen=True)
class Bias:
    """The mean relative bias of one image against another inside a mask."""

    relative: float  # sum(T - R) / max(sum(R), dark floor); NaN on an empty mask
    z: float  # the bias over its noise-predicted standard deviation
    failed: bool

    def describe(self, limit: float) -> str:
        """The failure's line: the metric, its value and the gate it broke."""
        return (
            f"bias {self.relative:+.2%} exceeds the gate of {limit:.2%} "
            f"(z {self.z:+.1f}, significant past {sidak_z():.1f})"
        )


def measure_bias(
    tracer: np.ndarray,
    reference: np.ndarray,
    noise: np.ndarray,
    mask: np.ndarray | None = None,
    limit: float = BIAS_REL_MAX,
) -> Bias:
    """The bias test of the module docstring; `noise` is the sum of both replicas.

    `limit` is the largest relative bias that passes (a scene's `bias_max`).
    """
    select = (lambda a: a.reshape(-1, 3)) if mask is None else (lambda a: a[mask])
    t, r, n = (np.asarray(select(x), np.float64) for x in (tracer, reference, noise))
    if t.size == 0:
        return Bias(float("nan"), float("nan"), False)
    diff = float((t - r).sum())
    scale = max(float(np.abs(r).sum()), DARK_RADIANCE * r.size)
    # A pixel's channels come from the same samples, so their errors add before squaring.
    sigma = math.sqrt(float((n.sum(axis=-1) ** 2).sum()))
    z = diff / sigma if sigma > 0.0 else (0.0 if diff == 0.0 else math.copysign(math.inf, diff))
    relative = diff / scale
    return Bias(relative, z, abs(relative) > limit and abs(z) > sidak_z())


@dataclass(frozen=True)
class Excess:
    """How far a mask's Delta E exceeds its noise prediction, and how surely."""

    mean: float  # mean over the mask of observed minus predicted Delta E; NaN when empty
    z: float  # (mean - margin) over its standard error
    failed: bool

    def describe(self, observed: float, predicted: float, margin: float) -> str:
        return (
            f"Delta E mean {observed:.4f} exceeds the {predicted:.4f} noise predicts "
            f"by more than {margin:g} (z {self.z:+.1f})"
        )


def measure_excess(
    observed: np.ndarray, predicted: np.ndarray, margin: float, mask: np.ndarray | None = None
) -> Excess:
    """Test 2 of the module docstring on per-pixel Delta E maps.

    Pixels are independent, so the mean of the per-pixel excess has a standard
    error of its spread over sqrt(n): a small mask's mean moves by more than
    the margin on noise alone (50 pixels of Delta E 0.5 at 16 spp move it by
    about 0.1), and only an excess the noise cannot explain fails.
    """
    o = observed.ravel() if mask is None else observed[mask]
    d = o - (predicted.ravel() if mask is None else predicted[mask])
    if d.size == 0:
        return Excess(float("nan"), float("nan"), False)
    mean = float(d.mean())
    se = float(d.std(ddof=1)) / math.sqrt(d.size) if d.size > 1 else 0.0
    if se > 0.0:
        z = (mean - margin) / se
    else:
        z = math.inf if mean > margin else -math.inf
    return Excess(mean, z, z > sidak_z())


def tracer_replica(first: np.ndarray, second: np.ndarray) -> np.ndarray:
    """The noise replica of `first` from a second render with an independent seed."""
    return (np.asarray(first, np.float64) - second) / math.sqrt(2.0)


def halves_replica(first: np.ndarray, second: np.ndarray) -> np.ndarray:
    """The noise replica of the mean of two independent, equal halves."""
    return (np.asarray(first, np.float64) - second) / 2.0


def predicted_maps(
    tracer_pair: tuple[np.ndarray, np.ndarray],
    halves: tuple[np.ndarray, np.ndarray],
    exposure: float = 1.0,
) -> ComparisonMaps:
    """Per pixel, at least the comparison a correct tracer would show against the reference.

    `tracer_pair` is the tracer's two renders (A judged, B), `halves` the
    reference's (R1, R2). Both figures compare A with ``B + (R1 - R2) / 2``,
    whose difference from A is ``eA - eB`` plus a replica of the reference's
    error. For a distance that is convex in the difference (a norm in Lab, as
    Delta E is to first order) Jensen's inequality gives E d(eA - eB) >= E
    d(eA): the gap between two independent renders is never smaller on
    average than one render's gap to the truth, whatever the shape of the
    noise. It is up to sqrt(2) larger for Gaussian noise, and equal where a
    pixel's few samples make its estimate jump between two values (an edge at
    16 spp), where a prediction scaled by 1/sqrt(2) reads low. So the
    prediction errs towards noise: it never cries wolf on noise alone, and a
    feature's error beyond it by the margins is an error. Both are real
    renders, so clipping at 0 and 1 affects them as it affects the images.
    SSIM's shortfall is that of the same pair.
    """
    a, b = (np.asarray(x, np.float64) for x in tracer_pair)
    r1, r2 = (np.asarray(x, np.float64) for x in halves)
    twin = b + (r1 - r2) / 2.0
    return ComparisonMaps(
        ssim=ssim_map(a, twin, exposure),
        delta_e=delta_e_map(a, twin, exposure),
        clipped_fraction=(clipped_fraction(a, exposure), clipped_fraction(twin, exposure)),
    )
