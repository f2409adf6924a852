"""Image comparison metrics, as docs/compare.md defines them.

- SSIM: scikit-image `structural_similarity` on sRGB-encoded images clipped to
  [0, 1], `channel_axis=2`, `data_range=1`; the full map is kept so that it
  can be averaged inside a feature's mask. Its 7 x 7 window shrinks to the
  largest odd size an image smaller than that holds, down to 1 x 1 for images
  of 1 or 2 pixels a side (then SSIM is the luminance term alone).
- Delta E: colour-science CIEDE2000 on linear sRGB clipped to [0, 1], converted
  to XYZ (D65) and then to Lab.
- FLIP (`harness.flip`, on request): LDR-FLIP on the same sRGB-encoded, clipped
  images as SSIM, at `flip.DEFAULT_PPD` pixels per degree; the second image is
  its reference.
Both images are first multiplied by the scene's exposure.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import asdict, dataclass

import numpy as np

from tracer.image_io import srgb_encode

from .flip import flip_map

# A pixel "clips" when a channel exceeds 1 after exposure; more than this
# fraction of clipped pixels hides brightness errors, so the scene gets a warning.
CLIP_WARNING_FRACTION = 0.01
# SSIM's window side: scikit-image's default 7 x 7 (docs/compare.md).
SSIM_WINDOW = 7


@dataclass(frozen=True)
class Metrics:
    """SSIM (mean of the map), CIEDE2000 statistics and the mean FLIP over a set of
    pixels; `flip` is NaN where no FLIP map was computed (or the set is empty)."""

    pixels: int
    ssim: float
    delta_e_mean: float
    delta_e_p99: float
    delta_e_max: float
    flip: float = math.nan

    def as_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True, eq=False)
class ComparisonMaps:
    """Per-pixel maps of one comparison: (H, W) SSIM, Delta E and, when asked, FLIP."""

    ssim: np.ndarray
    delta_e: np.ndarray
    clipped_fraction: tuple[float, float]  # of the two images, after exposure
    flip: np.ndarray | None = None  # None where FLIP was not computed

    def metrics(self, mask: np.ndarray | None = None) -> Metrics:
        """The statistics over `mask` (all pixels when None); NaN on an empty mask."""
        ssim = self.ssim if mask is None else self.ssim[mask]
        de = self.delta_e if mask is None else self.delta_e[mask]
        if de.size == 0:
            nan = float("nan")
            return Metrics(0, nan, nan, nan, nan)
        flip = math.nan
        if self.flip is not None:
            flip = float((self.flip if mask is None else self.flip[mask]).mean())
        return Metrics(
            pixels=int(de.size),
            ssim=float(ssim.mean()),
            delta_e_mean=float(de.mean()),
            delta_e_p99=float(np.percentile(de, 99)),
            delta_e_max=float(de.max()),
            flip=flip,
        )


def _check_pair(a: np.ndarray, b: np.ndarray) -> None:
    if a.shape != b.shape or a.ndim != 3 or a.shape[2] != 3:
        raise ValueError(f"images must both be (H, W, 3); got {a.shape} and {b.shape}")


def ssim_window(height: int, width: int) -> int:
    """SSIM's window side: 7 (docs/compare.md), or for an image narrower than that in either
    direction the largest odd size that fits it (5, 3, or 1 for images of 1 or 2 pixels)."""
    smallest = min(height, width, SSIM_WINDOW)
    return smallest if smallest % 2 else smallest - 1


def ssim_map(a: np.ndarray, b: np.ndarray, exposure: float = 1.0) -> np.ndarray:
    """Per-pixel SSIM of two linear images (mean over channels), with the window
    `ssim_window` gives: 7 x 7, smaller only for images smaller than that."""
    from skimage.metrics import structural_similarity

    _check_pair(a, b)
    ea = srgb_encode(np.asarray(a, np.float64) * exposure)
    eb = srgb_encode(np.asarray(b, np.float64) * exposure)
    win = ssim_window(*a.shape[:2])
    # A 1 x 1 window has no sample covariance (it divides by n - 1 = 0); its population
    # variances are 0, so SSIM there is the luminance term alone.
    _, full = structural_similarity(
        ea, eb, channel_axis=2, data_range=1.0, full=True, win_size=win,
        use_sample_covariance=win > 1,
    )  # fmt: skip
    return full.mean(axis=2)


def _colour():
    """colour-science, imported without its warning about matplotlib (never used here)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        import colour
    return colour


def linear_to_lab(image: np.ndarray) -> np.ndarray:
    """Linear sRGB, clipped to [0, 1], to CIE Lab under D65."""
    colour = _colour()
    xyz = colour.sRGB_to_XYZ(np.clip(image, 0.0, 1.0), apply_cctf_decoding=False)
    d65 = colour.CCS_ILLUMINANTS["CIE 1931 2 Degree Standard Observer"]["D65"]
    return colour.XYZ_to_Lab(xyz, illuminant=d65)


def delta_e_map(a: np.ndarray, b: np.ndarray, exposure: float = 1.0) -> np.ndarray:
    """Per-pixel CIEDE2000 of two linear images."""
    colour = _colour()
    _check_pair(a, b)
    lab_a = linear_to_lab(np.asarray(a, np.float64) * exposure)
    lab_b = linear_to_lab(np.asarray(b, np.float64) * exposure)
    return colour.delta_E(lab_a, lab_b, method="CIE 2000")


def clipped_fraction(image: np.ndarray, exposure: float = 1.0) -> float:
    """Fraction of pixels with a channel above 1 after exposure."""
    return float((np.asarray(image) * exposure > 1.0).any(axis=2).mean())


def compare_images(
    a: np.ndarray, b: np.ndarray, exposure: float = 1.0, flip: bool = False
) -> ComparisonMaps:
    """The SSIM and Delta E maps of two linear (H, W, 3) images, and with `flip` their
    LDR-FLIP map (`b` its reference)."""
    return ComparisonMaps(
        ssim=ssim_map(a, b, exposure),
        delta_e=delta_e_map(a, b, exposure),
        clipped_fraction=(clipped_fraction(a, exposure), clipped_fraction(b, exposure)),
        flip=flip_map(a, b, exposure) if flip else None,
    )
