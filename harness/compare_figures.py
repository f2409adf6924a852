"""What `tracer compare` measures: per-pixel maps of two images and their figures.

SSIM and Delta E are `harness.metrics`' (docs/compare.md), FLIP is `harness.flip`'s;
the absolute error is |A - B| of the linear images after the exposure, per
channel. The second image is the reference (FLIP is not symmetric).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .compare_gates import FIGURES
from .flip import DEFAULT_PPD, flip_map
from .metrics import compare_images


@dataclass(frozen=True, eq=False)
class CompareMaps:
    """(H, W) SSIM, Delta E and FLIP maps, and the (H, W, 3) absolute error."""

    ssim: np.ndarray
    delta_e: np.ndarray
    flip: np.ndarray
    abs_error: np.ndarray

    def figures(self) -> dict[str, float]:
        """Every figure of `FIGURES`, by name."""
        values = {
            "ssim": self.ssim.mean(),
            "delta_e_mean": self.delta_e.mean(),
            "delta_e_p99": np.percentile(self.delta_e, 99),
            "delta_e_max": self.delta_e.max(),
            "flip": self.flip.mean(),
            "flip_p99": np.percentile(self.flip, 99),
            "abs_error_mean": self.abs_error.mean(),
            "abs_error_max": self.abs_error.max(),
        }
        return {name: float(values[name]) for name in FIGURES}


def compare_maps(
    test: np.ndarray,
    reference: np.ndarray,
    exposure: float = 1.0,
    flip_hdr: bool = False,
    ppd: float = DEFAULT_PPD,
) -> CompareMaps:
    """The maps of two linear (H, W, 3) images of the same shape."""
    maps = compare_images(test, reference, exposure)
    return CompareMaps(
        ssim=maps.ssim,
        delta_e=maps.delta_e,
        flip=flip_map(test, reference, exposure, flip_hdr, ppd),
        abs_error=np.abs(np.asarray(test, np.float64) - reference) * exposure,
    )
