"""False-colour maps for the report: Delta E heatmaps, SSIM and FLIP maps, as 8-bit RGB."""

from __future__ import annotations

import numpy as np

# Control points of a perceptually ordered black-purple-orange-yellow ramp
# (close to matplotlib's "inferno"), interpolated linearly.
_RAMP = np.array(
    [
        [0.000, 0.000, 0.016],
        [0.258, 0.039, 0.406],
        [0.576, 0.149, 0.404],
        [0.865, 0.317, 0.226],
        [0.988, 0.645, 0.040],
        [0.988, 1.000, 0.645],
    ]
)

# The Delta E heatmap saturates here: 5 units is a difference anyone sees,
# five times the default p99 gate.
DELTA_E_SCALE_MAX = 5.0
# SSIM maps show [0.9, 1]: below 0.9 a pixel's neighbourhood is plainly wrong.
SSIM_SCALE_MIN = 0.9


def ramp(values: np.ndarray) -> np.ndarray:
    """Map values in [0, 1] to 8-bit RGB along the ramp."""
    x = np.clip(np.nan_to_num(values), 0.0, 1.0) * (len(_RAMP) - 1)
    i = np.minimum(x.astype(int), len(_RAMP) - 2)
    f = (x - i)[..., None]
    rgb = _RAMP[i] * (1 - f) + _RAMP[i + 1] * f
    return np.round(rgb * 255).astype(np.uint8)


def delta_e_heatmap(delta_e: np.ndarray) -> np.ndarray:
    return ramp(delta_e / DELTA_E_SCALE_MAX)


def ssim_heatmap(ssim: np.ndarray) -> np.ndarray:
    """1 (identical) is dark; lower similarity glows."""
    return ramp((1.0 - ssim) / (1.0 - SSIM_SCALE_MIN))


def flip_heatmap(flip: np.ndarray) -> np.ndarray:
    """FLIP over its whole range, 0 (no visible difference) dark to 1 bright."""
    return ramp(flip)


def colour_bar(width: int = 256, height: int = 12) -> np.ndarray:
    return np.repeat(ramp(np.linspace(0.0, 1.0, width))[None], height, axis=0)
