"""FLIP (Andersson et al. 2020, NVIDIA's `flip-evaluator`): a per-pixel error in [0, 1]
modelled on what a viewer flipping between the two images notices.

- LDR-FLIP (the default) is computed on the same sRGB-encoded images clipped to
  [0, 1] as SSIM (`harness.metrics`), after the exposure.
- HDR-FLIP (``hdr=True``) takes the linear images after the exposure (negative
  values clipped to 0) and tone-maps them over the range of exposures FLIP picks
  from the reference.
- The viewing condition is pixels per degree of visual angle: `DEFAULT_PPD`,
  FLIP's own default (a 0.7 m wide 4K display seen from 0.7 m).

FLIP is not symmetric: the second image is the reference.
"""

from __future__ import annotations

import math

import numpy as np

from tracer.srgb import srgb_encode

from .errors import UsageError

# FLIP's default viewing condition, pixels per degree of visual angle.
DEFAULT_PPD = 67.0


def check_ppd(ppd: float) -> float:
    """`ppd` when it is a positive finite number; UsageError otherwise (FLIP itself exits)."""
    if not (math.isfinite(ppd) and ppd > 0):
        raise UsageError(f"--ppd: expected a positive number of pixels per degree, got {ppd}")
    return ppd


def flip_map(
    test: np.ndarray,
    reference: np.ndarray,
    exposure: float = 1.0,
    hdr: bool = False,
    ppd: float = DEFAULT_PPD,
) -> np.ndarray:
    """The (H, W) FLIP error map of two linear (H, W, 3) images."""
    try:
        import flip_evaluator
    except ImportError:
        raise UsageError(
            "FLIP needs the flip-evaluator package: pip install -e '.[harness]'"
        ) from None
    check_ppd(ppd)
    if hdr:
        a, b = (np.maximum(np.asarray(x, np.float64) * exposure, 0.0) for x in (test, reference))
    else:
        a, b = (srgb_encode(np.asarray(x, np.float64) * exposure) for x in (test, reference))
    a, b = (np.ascontiguousarray(x, np.float32) for x in (a, b))
    error, _mean, _used = flip_evaluator.evaluate(
        b, a, "HDR" if hdr else "LDR", inputsRGB=not hdr, applyMagma=False,
        computeMeanError=False, parameters={"ppd": float(ppd)},
    )  # fmt: skip
    return np.asarray(error, np.float32).reshape(a.shape[:2])
