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

1. Bias. The mean relative bias ``sum(T - R) / sum(R)`` (all channels) fails
   when it exceeds `BIAS_REL_MAX` *and* is significant: its z-score, against
   the variance that the replicas estimate (the sum of their squares), passes
   the two-sided critical value of a family-wise level `FAMILY_WISE_ALPHA`
   over `FAMILY_SIZE` tests (Sidak). Pixels are independent (each pixel's
   random numbers are its own), so the variance of the sum is the sum of the
   pixels' variances; a pixel's three channels come from the same samples, so
   its variance is that of its channels' sum. A 2% light shows as a 2% bias
   over every lit pixel: far more sensitive than any per-pixel test.
2. What noise cannot explain. The *predicted* figures (`predicted_maps`) are
   what the tracer's two renders and the reference's two halves show against
   each other, scaled to the error of one render against the reference.
   SSIM's shortfall, Delta E mean and Delta E p99 may each exceed their
   prediction by the scene's margins (`harness.gates`: 0.001 of SSIM, 0.05
   and 1.0 of Delta E by default), no more. At the suite's 256 spp the
   prediction is near zero and the margins are the old fixed gates; at 16
   spp they widen by what the noise adds.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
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
# The predicted Delta E (mean and p99) is read this much higher. With few
# samples a pixel's estimate takes few discrete values, and the twin's error,
# built from the difference of two such estimates, is more spread than one
# estimate's own; Delta E grows slower than the difference, so the twin reads
# low: observed / predicted reached 1.21 over the suite's masks at 16 spp
# (mirror-sphere's shadow), 1.0-1.1 at 64 and 256 spp.
DELTA_E_PREDICTION_SCALE = 1.25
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

    def as_dict(self) -> dict:
        return asdict(self)

    def describe(self) -> str:
        return f"bias {self.relative:+.2%} (z {self.z:+.1f})"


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
    """Per pixel, the comparison a correct tracer would show against the reference.

    `tracer_pair` is the tracer's two renders (A judged, B), `halves` the
    reference's (R1, R2). Delta E is measured between A and
    ``A + (B - A) / sqrt(2) + (R1 - R2) / 2``, whose difference from A is
    distributed as the two estimates' errors together; the tracer part is a
    convex combination of two renders, so it never leaves the range the
    samples can take (a shadow's edge stays >= 0), and Delta E's curvature is
    met at the right scale (where samples are few it still reads low, hence
    `DELTA_E_PREDICTION_SCALE`). SSIM depends on each image's own variance too,
    which no pair built from these renders reproduces exactly, so its
    shortfall is that of A against B (twice the tracer's variance: the
    prediction errs towards more noise) plus a quarter of R1's against R2's
    (four times the reference mean's variance).
    """
    a, b = (np.asarray(x, np.float64) for x in tracer_pair)
    r1, r2 = (np.asarray(x, np.float64) for x in halves)
    twin = a + (b - a) / math.sqrt(2.0) + (r1 - r2) / 2.0
    shortfall = (1.0 - ssim_map(a, b, exposure)) + (1.0 - ssim_map(r1, r2, exposure)) / 4.0
    return ComparisonMaps(
        ssim=1.0 - shortfall,
        delta_e=DELTA_E_PREDICTION_SCALE * delta_e_map(a, twin, exposure),
        clipped_fraction=(clipped_fraction(a, exposure), clipped_fraction(twin, exposure)),
    )
