"""Image comparison metrics, exactly as DESIGN.md defines them.

- SSIM: scikit-image `structural_similarity` on sRGB-encoded images clipped to
  [0, 1], `channel_axis=2`, `data_range=1`; the full map is kept so that it
  can be averaged inside a feature's mask.
- Delta E: colour-science CIEDE2000 on linear sRGB clipped to [0, 1], converted
  to XYZ (D65) and then to Lab.
Both images are first multiplied by the scene's exposure.
"""

from __future__ import annotations

import warnings
from dataclasses import asdict, dataclass

import numpy as np

from tracer.image_io import srgb_encode

# A pixel "clips" when a channel exceeds 1 after exposure; more than this
# fraction of clipped pixels hides brightness errors, so the scene gets a warning.
CLIP_WARNING_FRACTION = 0.01


@dataclass(frozen=True)
class Metrics:
    """SSIM (mean of the map) and CIEDE2000 statistics over a set of pixels."""

    pixels: int
    ssim: float
    delta_e_mean: float
    delta_e_p99: float
    delta_e_max: float

    def as_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True, eq=False)
class ComparisonMaps:
    """Per-pixel maps of one comparison: (H, W) SSIM and Delta E."""

    ssim: np.ndarray
    delta_e: np.ndarray
    clipped_fraction: tuple[float, float]  # of the two images, after exposure

    def metrics(self, mask: np.ndarray | None = None) -> Metrics:
        """The statistics over `mask` (all pixels when None); NaN on an empty mask."""
        ssim = self.ssim if mask is None else self.ssim[mask]
        de = self.delta_e if mask is None else self.delta_e[mask]
        if de.size == 0:
            nan = float("nan")
            return Metrics(0, nan, nan, nan, nan)
        return Metrics(
            pixels=int(de.size),
            ssim=float(ssim.mean()),
            delta_e_mean=float(de.mean()),
            delta_e_p99=float(np.percentile(de, 99)),
            delta_e_max=float(de.max()),
        )


def _check_pair(a: np.ndarray, b: np.ndarray) -> None:
    if a.shape != b.shape or a.ndim != 3 or a.shape[2] != 3:
        raise ValueError(f"images must both be (H, W, 3); got {a.shape} and {b.shape}")


def ssim_map(a: np.ndarray, b: np.ndarray, exposure: float = 1.0) -> np.ndarray:
    """Per-pixel SSIM of two linear images (mean over channels)."""
    from skimage.metrics import structural_similarity

    _check_pair(a, b)
    ea = srgb_encode(np.asarray(a, np.float64) * exposure)
    eb = srgb_encode(np.asarray(b, np.float64) * exposure)
    # SSIM's 7x7 window needs images at least that large; smaller ones use their odd size.
    win = min(7, *(s if s % 2 else s - 1 for s in a.shape[:2]))
    _, full = structural_similarity(
        ea, eb, channel_axis=2, data_range=1.0, full=True, win_size=max(win, 3)
    )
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


def compare_images(a: np.ndarray, b: np.ndarray, exposure: float = 1.0) -> ComparisonMaps:
    """The SSIM and Delta E maps of two linear (H, W, 3) images."""
    return ComparisonMaps(
        ssim=ssim_map(a, b, exposure),
        delta_e=delta_e_map(a, b, exposure),
        clipped_fraction=(clipped_fraction(a, exposure), clipped_fraction(b, exposure)),
    )
