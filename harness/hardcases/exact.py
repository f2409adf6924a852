"""Ground truth on the exact float inputs, in 100-digit decimal arithmetic.

Every float is a binary fraction, so `Decimal(float)` is exact, and sums and
products of a few of them need at most ~70 significant digits: the quadratic
discriminants below are computed without any rounding, and square roots and
quotients to 100 digits, far beyond what double precision can tell apart.
Standard library only (no mpmath dependency).
"""

from __future__ import annotations

from dataclasses import dataclass
from decimal import Context, Decimal

import numpy as np

# 100 digits: exact for products of four doubles (4 x 53 bits = 64 digits)
# with room for the sums; quotients and roots err by 1e-100 relative.
_CTX = Context(prec=100)


def dec(x: float) -> Decimal:
    """The exact value of a float."""
    return Decimal(float(x))


def _dot(a, b) -> Decimal:
    return _CTX.add(
        _CTX.add(_CTX.multiply(a[0], b[0]), _CTX.multiply(a[1], b[1])), _CTX.multiply(a[2], b[2])
    )


@dataclass(frozen=True)
class QuadricHit:
    """A ray against a sphere or a cylinder's circle, exactly.

    `hits`: the ray meets the surface at some t > 0; `t`: the nearest such t
    (inf on a miss); `closeness`: |l^2 - r^2| / r^2 with l the closest approach,
    how far the ray is from tangency.
    """

    hits: bool
    t: float
    closeness: float


def _quadric(f: list[Decimal], d: list[Decimal], r: Decimal) -> QuadricHit:
    """Roots of |f + t d|^2 = r^2 (f: origin relative to the centre or axis)."""
    a, b, c = _dot(d, d), _dot(f, d), _CTX.subtract(_dot(f, f), _CTX.multiply(r, r))
    disc = _CTX.subtract(_CTX.multiply(b, b), _CTX.multiply(a, c))  # exact
    r2 = _CTX.multiply(r, r)
    closeness = float(abs(disc) / _CTX.multiply(a, r2)) if a else float("inf")
    if a == 0 or disc < 0:
        return QuadricHit(False, float("inf"), closeness)
    root = _CTX.sqrt(disc)
    for t in (_CTX.divide(-b - root, a), _CTX.divide(-b + root, a)):
        if t > 0:
            return QuadricHit(True, float(t), closeness)
    return QuadricHit(False, float("inf"), closeness)


def sphere_hits(o: np.ndarray, d: np.ndarray, centre, radius: float) -> list[QuadricHit]:
    """Exact `QuadricHit` of each ray (rows of o, d) against one sphere."""
    c = [dec(x) for x in centre]
    r = dec(radius)
    return [
        _quadric([dec(oi[k]) - c[k] for k in range(3)], [dec(x) for x in di], r)
        for oi, di in zip(o, d, strict=True)
    ]


def cylinder_hits(
    o: np.ndarray, d: np.ndarray, axis: int, centre, radius: float
) -> list[QuadricHit]:
    """Exact `QuadricHit` of each ray against an infinite cylinder along `axis`."""
    across = [k for k in range(3) if k != axis]
    c = [dec(centre[k]) for k in across]
    r = dec(radius)
    zero = Decimal(0)
    return [
        _quadric(
            [dec(oi[k]) - ck for k, ck in zip(across, c, strict=True)] + [zero],
            [dec(di[k]) for k in across] + [zero],
            r,
        )
        for oi, di in zip(o, d, strict=True)
    ]


def plane_t(o: np.ndarray, d: np.ndarray, normal, offset: float) -> np.ndarray:
    """Exact t where each ray meets normal . x + offset = 0 (inf if parallel or t <= 0)."""
    n = [dec(x) for x in normal]
    out = np.full(len(o), np.inf)
    for i, (oi, di) in enumerate(zip(o, d, strict=True)):
        denom = _dot(n, [dec(x) for x in di])
        if denom == 0:
            continue
        t = _CTX.divide(-(_dot(n, [dec(x) for x in oi]) + dec(offset)), denom)
        if t > 0:
            out[i] = float(t)
    return out
