"""Plane cases: rays at grazing angles 10^-k, parallel rays, origins on the plane,
and coplanar floors.

The grazing plane is tilted, normal (1, 2, 2) through the origin, so N . d is a
sum of terms that cancel; its exact t = -(n . o + d) / (n . d) (`exact.plane_t`)
does not depend on the normal's length, so the truth is on the plane as written.
"""

from __future__ import annotations

import numpy as np

from tracer.scene import Mesh, Plane

from . import exact
from .inputs import f32, hemisphere_directions, rng, tangent_frame, unit
from .measure import hit_figures
from .record import INTERSECT_MODES, CaseRecord
from .scenes import MATTE

RAYS = 2000
EPS53 = 2.0**-53
TILTED = (1.0, 2.0, 2.0)
# Grazing t: rel. error <= PLANE_T_ULPS * 2^-53 * kappa, kappa the condition of
# t = -(n.o + d) / (n.d): sum|n_i d_i| / |n.d| + sum|n_i o_i| / |n.o + d| + 1.
# 16 ulps cover the normalisation of n, both dot products and the division.
PLANE_T_ULPS = 16.0
# Mitsuba's plane stand-in half-size: beyond t = h / 1e-7 = 2e7.
STANDIN = 1e8
# Coplanar floors: the planes' t = -o_y / d_y is a couple of roundings, but the
# watertight triangle's t sums vertex coordinates up to QUAD_HALF: its error is
# a few ulps of QUAD_HALF, relative to t >= 0.5. 16 ulps of QUAD_HALF / t_min.
COPLANAR_T_ULPS = 16.0
QUAD_HALF = 1000.0


def _condition(n: np.ndarray, o: np.ndarray, d: np.ndarray) -> np.ndarray:
    along = np.abs(d * n).sum(1) / np.abs(d @ n)
    height = np.abs(o * n).sum(1) / np.abs(o @ n)
    return along + height + 1.0


def _grazing_rays(gen, k: int):
    n = unit(np.asarray(TILTED)[None])[0]
    base = gen.uniform(-5, 5, size=(RAYS, 3))
    base -= np.outer(base @ n, n)
    o = f32(base + gen.uniform(0.5, 2.0, size=(RAYS, 1)) * n)
    t1, t2 = tangent_frame(np.repeat(n[None], RAYS, axis=0))
    phi = gen.uniform(0, 2 * np.pi, size=(RAYS, 1))
    theta = 10.0**-k
    d = f32(np.cos(theta) * (np.cos(phi) * t1 + np.sin(phi) * t2) - np.sin(theta) * n)
    return n, o, d, theta


def grazing_plane(k: int, mitsuba: bool = True) -> CaseRecord:
    """Rays meeting the tilted plane at 10^-k radians; t relative error."""
    n, o, d, theta = _grazing_rays(rng(50 + k), k)
    keep = -(d @ n) > 0.5 * np.sin(theta)  # float32 rounding kept the ray grazing inwards
    o, d = o[keep], d[keep]
    truth = exact.plane_t(o, d, TILTED, 0.0)

    def score(t, prim):
        err = np.abs(t - truth) / truth
        return float(np.max(np.where(np.isnan(err), np.inf, err)))

    figures = hit_figures(
        [Plane(TILTED, 0.0, MATTE)], o, d, score, INTERSECT_MODES, mitsuba, standin_size=STANDIN
    )
    tolerance = PLANE_T_ULPS * EPS53 * float(_condition(n, o, d).max())
    return CaseRecord(
        f"plane-grazing-1e-{k}",
        f"plane normal (1, 2, 2) through the origin, {len(o)} rays from 0.5..2 above it "
        f"meeting it at {theta:g} rad",
        "exact t (100-digit decimal) on the float32 rays and the plane as written",
        "t relative error (max)",
        "relative",
        figures,
        tolerance,
        f"{PLANE_T_ULPS:g} double ulps times the condition number of t (~1/angle)",
        samples=int(keep.sum()),
        excluded=int((~keep).sum()),
    )


def parallel_plane(mitsuba: bool = True) -> CaseRecord:
    """Rays exactly parallel to the tilted plane: above it, below it, and in it."""
    gen = rng(60)
    # Integer combinations of (2, -1, 0) and (0, 1, -1): exactly orthogonal to (1, 2, 2).
    ab = gen.integers(-4, 5, size=(RAYS, 2))
    ab[(ab == 0).all(1)] = (1, 1)
    d = ab[:, :1] * np.array([2.0, -1.0, 0.0]) + ab[:, 1:] * np.array([0.0, 1.0, -1.0])
    o = ab[:, ::-1] * 0.25 @ np.array([[2.0, -1.0, 0.0], [0.0, 1.0, -1.0]])  # in the plane
    third = RAYS // 3
    o[:third] += 0.25 * np.asarray(TILTED)  # above
    o[third : 2 * third] -= 0.25 * np.asarray(TILTED)  # below

    def score(t, prim):
        return float((np.isfinite(t) | np.isnan(t) | (prim >= 0)).sum())

    figures = hit_figures(
        [Plane(TILTED, 0.0, MATTE)], o, d, score, INTERSECT_MODES, mitsuba, standin_size=STANDIN
    )
    return CaseRecord(
        "plane-parallel-rays",
        f"{RAYS} rays with n . d = 0 exactly against the plane normal (1, 2, 2): a third above "
        "it, a third below, a third lying in it",
        "closed form: a parallel ray never crosses the plane (one lying in it misses by the "
        "tracer's documented convention)",
        "hits or NaN t",
        f"rays of {RAYS}",
        figures,
        samples=RAYS,
    )


def origins_on_plane(mitsuba: bool = True) -> CaseRecord:
    """Rays starting exactly on the plane y = 0, leaving it or entering it."""
    gen = rng(61)
    o = f32(np.stack([gen.uniform(-5, 5, RAYS), np.zeros(RAYS), gen.uniform(-5, 5, RAYS)], 1))
    d, _ = hemisphere_directions(gen, np.repeat([[0.0, 1.0, 0.0]], RAYS, axis=0), 0.01)
    d[::2, 1] *= -1.0
    d = f32(d)

    def score(t, prim):
        return float((np.isfinite(t) | np.isnan(t)).sum())

    figures = hit_figures(
        [Plane((0.0, 1.0, 0.0), 0.0, MATTE)],
        o,
        d,
        score,
        INTERSECT_MODES,
        mitsuba,
        standin_size=STANDIN,
    )
    return CaseRecord(
        "plane-origins-on-plane",
        f"{RAYS} rays starting exactly on y = 0, half leaving it, half entering it",
        "closed form: the only common point is at t = 0, outside the open range t > 0",
        "hits or NaN t",
        f"rays of {RAYS}",
        figures,
        samples=RAYS,
    )


def _floor_quad(half: float) -> Mesh:
    v = np.array([[-half, 0, -half], [half, 0, -half], [half, 0, half], [-half, 0, half]], float)
    return Mesh(None, v, np.array([[0, 2, 1], [0, 3, 2]], np.int32), MATTE)


def coplanar_floors(mitsuba: bool = True) -> CaseRecord:
    """Three coincident floors (plane, plane with a scaled normal, a quad mesh); t exact."""
    gen = rng(62)
    o = f32(
        np.stack([gen.uniform(-5, 5, RAYS), gen.uniform(0.5, 5, RAYS), gen.uniform(-5, 5, RAYS)], 1)
    )
    w, _ = hemisphere_directions(gen, np.repeat([[0.0, -1.0, 0.0]], RAYS, axis=0), 0.05)
    d = f32(w)
    truth = -o[:, 1] / d[:, 1]
    objects = [
        Plane((0.0, 1.0, 0.0), 0.0, MATTE),
        Plane((0.0, 3.0, 0.0), 0.0, MATTE),
        _floor_quad(QUAD_HALF),
    ]

    def score(t, prim):
        err = np.abs(t - truth) / truth
        return float(np.max(np.where(np.isnan(err) | (prim < 0), np.inf, err)))

    figures = hit_figures(objects, o, d, score, INTERSECT_MODES, mitsuba, standin_size=1e4)
    return CaseRecord(
        "coplanar-floors",
        f"three coincident floors at y = 0 (plane, plane with normal (0, 3, 0), a 2000-unit "
        f"quad mesh), {RAYS} rays from above",
        "closed form t = -o_y / d_y (any of the three is a correct first hit)",
        "t relative error (max)",
        "relative",
        figures,
        COPLANAR_T_ULPS * EPS53 * QUAD_HALF / float(truth.min()),
        f"{COPLANAR_T_ULPS:g} double ulps of the quad's half-size {QUAD_HALF:g} over the "
        "smallest t: the watertight triangle's t sums vertex coordinates",
        samples=RAYS,
    )
