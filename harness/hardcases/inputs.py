"""Ray inputs every renderer reads exactly: float32 values held in float64.

Mitsuba's `llvm_ad_rgb` and the tutorial's algorithms read float32; the tracer
reads float64. Rounding every input (ray origins and directions, centres, radii,
vertices, lights) to float32 first gives all of them the same exact numbers, so
one ground truth, computed on those numbers, judges them all.
"""

from __future__ import annotations

import numpy as np

# Every case draws from its own generator seeded with this, so figures repeat.
SEED = 20240605


def f32(x) -> np.ndarray:
    """`x` rounded to float32 and held as float64 (exact in both)."""
    return np.asarray(x, dtype=np.float64).astype(np.float32).astype(np.float64)


def f32_scalar(x: float) -> float:
    """A scalar rounded to float32, as a Python float."""
    return float(np.float32(x))


def rng(salt: int = 0) -> np.random.Generator:
    """The seeded generator of a case; `salt` tells the cases apart."""
    return np.random.default_rng([SEED, salt])


def unit(v: np.ndarray) -> np.ndarray:
    """Rows of `v` scaled to unit length."""
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def random_directions(gen: np.random.Generator, n: int) -> np.ndarray:
    """`n` unit vectors uniform on the sphere, float64 (N, 3)."""
    return unit(gen.normal(size=(n, 3)))


def tangent_frame(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit rows orthogonal to each unit row of `n` and to each other."""
    helper = np.where(np.abs(n[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    t1 = unit(np.cross(helper, n))
    return t1, np.cross(n, t1)


def _around(gen: np.random.Generator, n: np.ndarray, cos: np.ndarray) -> np.ndarray:
    """Unit directions at cosines `cos` to the unit rows of `n`, uniform in azimuth."""
    phi = gen.uniform(0.0, 2 * np.pi, size=len(n))
    sin = np.sqrt(1.0 - cos**2)
    t1, t2 = tangent_frame(n)
    return n * cos[:, None] + t1 * (sin * np.cos(phi))[:, None] + t2 * (sin * np.sin(phi))[:, None]


def hemisphere_directions(
    gen: np.random.Generator, n: np.ndarray, min_cos: float
) -> tuple[np.ndarray, np.ndarray]:
    """One direction per unit row of `n`, uniform on its hemisphere with n.w >= min_cos.

    Returns the directions and their cosines to `n`.
    """
    cos = gen.uniform(min_cos, 1.0, size=len(n))
    return _around(gen, n, cos), cos


def grazing_directions(
    gen: np.random.Generator, n: np.ndarray, lowest: float
) -> tuple[np.ndarray, np.ndarray]:
    """Like `hemisphere_directions`, but n.w log-uniform in [lowest, 1]: mostly grazing."""
    cos = 10.0 ** gen.uniform(np.log10(lowest), 0.0, size=len(n))
    return _around(gen, n, cos), cos
