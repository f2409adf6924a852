"""Sphere cases: far, tiny, near tangency, tangent at the surface, huge, and concentric
with shrinking gaps.

Rays start at or near the origin; the sphere is `distance` away. The truth is
the exact hit/miss (or t) of each float32 ray on the float32 sphere
(`exact.sphere_hits`); for rays tangent at the surface (a cylinder's too) it is
the closed form: a double root at t = 0, a miss.
"""

from __future__ import annotations

import numpy as np

from tracer.scene import InfiniteCylinder, Sphere

from . import exact
from .inputs import f32, f32_scalar, rng, unit
from .measure import hit_figures
from .record import INTERSECT_MODES, CaseRecord, percent, power_label
from .scenes import MATTE

RAYS = 4000
EPS64 = 2.0**-52
# Rays closer to tangency than this many double ulps of the distance/radius
# ratio are left out: there the tracer's closest approach, which carries an
# error of a few ulps of |origin - centre|, cannot tell hit from miss.
TANGENCY_BAND_ULPS = 64.0
# Huge sphere: t = c / q with c = |f|^2 - r^2 cancelling; c carries ~3 ulps of
# r^2, i.e. a relative error ~3 * 2^-53 * r / (2 h) for a ray starting h above
# the surface (1e-10 for r = 2^20, h ~ 1); 1e-8 leaves a hundredfold margin.
HUGE_SPHERE_T_REL = 1e-8
HUGE_RADIUS = 2.0**20

_HIT_TRUTH = "exact (100-digit decimal) discriminant of each float32 ray on the float32 sphere"


def _disk_targets(gen, centre: np.ndarray, spread: float, n: int) -> np.ndarray:
    """Points in a disk of radius `spread` around `centre`, across the z axis."""
    r = spread * np.sqrt(gen.uniform(size=n))
    phi = gen.uniform(0, 2 * np.pi, size=n)
    return centre + np.stack([r * np.cos(phi), r * np.sin(phi), np.zeros(n)], axis=1)


def _hit_miss_record(name: str, setup: str, sphere: Sphere, o, d, mitsuba: bool) -> CaseRecord:
    """Wrong hit/miss percentage of rays (o, d) against one sphere."""
    truth = exact.sphere_hits(o, d, sphere.center, sphere.radius)
    ratio = float(np.linalg.norm(np.subtract(sphere.center, o[0]))) / sphere.radius
    band = TANGENCY_BAND_ULPS * EPS64 * max(1.0, ratio)
    keep = np.array([h.closeness > band for h in truth])
    expect = np.array([h.hits for h in truth])[keep]
    o, d = o[keep], d[keep]

    def score(t, prim):
        wrong = (np.isfinite(t) & (prim == 0)) != expect
        return percent(int((wrong | np.isnan(t)).sum()), len(t))

    figures = hit_figures([sphere], o, d, score, INTERSECT_MODES, mitsuba)
    return CaseRecord(
        name,
        setup,
        _HIT_TRUTH,
        "wrong hit/miss",
        "% of rays",
        figures,
        samples=int(keep.sum()),
        excluded=int((~keep).sum()),
    )


def far_sphere(ratio: float, mitsuba: bool = True) -> CaseRecord:
    """A unit sphere `ratio` units away; rays aimed across 1.5 radii of it."""
    gen = rng(1)
    centre = np.array([0.0, 0.0, f32_scalar(ratio)])
    d = f32(unit(_disk_targets(gen, centre, 1.5, RAYS)))
    sphere = Sphere(tuple(centre), 1.0, MATTE)
    setup = (
        f"unit sphere at distance {ratio:g} from the ray origins, {RAYS} rays aimed "
        "uniformly over a disk of 1.5 radii"
    )
    return _hit_miss_record(
        f"far-sphere-{power_label(ratio)}", setup, sphere, np.zeros_like(d), d, mitsuba
    )


def tiny_sphere(radius: float, mitsuba: bool = True) -> CaseRecord:
    """A sphere of `radius` one unit away; rays aimed across 1.5 radii of it."""
    gen = rng(2)
    r = f32_scalar(radius)
    centre = np.array([0.0, 0.0, 1.0])
    d = f32(unit(_disk_targets(gen, centre, 1.5 * r, RAYS)))
    setup = f"sphere of radius {r:.3g} one unit from the origins, rays over a disk of 1.5 radii"
    sphere = Sphere(tuple(centre), r, MATTE)
    return _hit_miss_record(
        f"tiny-sphere-{power_label(radius)}", setup, sphere, np.zeros_like(d), d, mitsuba
    )


def grazing_sphere(k: int, mitsuba: bool = True) -> CaseRecord:
    """Rays whose closest approach to a unit sphere 5 away is r (1 +- u 10^-k)."""
    gen = rng(3 + k)
    dist = 5.0
    s = gen.choice([-1.0, 1.0], size=RAYS) * gen.uniform(0.1, 1.0, size=RAYS) * 10.0**-k
    sin_a = (1.0 + s) / dist
    phi = gen.uniform(0, 2 * np.pi, size=RAYS)
    cos_a = np.sqrt(1 - sin_a**2)
    d = f32(np.stack([sin_a * np.cos(phi), sin_a * np.sin(phi), cos_a], axis=1))
    setup = (
        f"unit sphere 5 away, {RAYS} rays whose closest approach is r (1 +- u 1e-{k}), "
        "u in [0.1, 1], half hitting"
    )
    sphere = Sphere((0.0, 0.0, dist), 1.0, MATTE)
    return _hit_miss_record(f"grazing-sphere-1e-{k}", setup, sphere, np.zeros_like(d), d, mitsuba)


def huge_sphere(mitsuba: bool = True) -> CaseRecord:
    """A sphere of radius 2^20 whose top touches y = 0; rays from heights 0.5..2 above it."""
    gen = rng(4)
    centre = (0.0, -HUGE_RADIUS, 0.0)
    n = RAYS // 4
    o = f32(np.stack([gen.uniform(-2, 2, n), gen.uniform(0.5, 2.0, n), gen.uniform(-2, 2, n)], 1))
    target = np.stack([gen.uniform(-4, 4, n), np.zeros(n), gen.uniform(-4, 4, n)], axis=1)
    d = f32(unit(target - o))
    truth = np.array([h.t for h in exact.sphere_hits(o, d, centre, HUGE_RADIUS)])

    def score(t, prim):
        err = np.abs(t - truth) / truth
        return float(np.max(np.where(np.isnan(err), np.inf, err)))

    figures = hit_figures(
        [Sphere(centre, HUGE_RADIUS, MATTE)], o, d, score, INTERSECT_MODES, mitsuba
    )
    return CaseRecord(
        "huge-sphere-2^20",
        f"sphere of radius 2^20 (1.05e6) touching y = 0, {n} rays from 0.5..2 above it, "
        "aimed within 4 units of the contact point",
        "exact nearest root t (100-digit decimal) on the float32 inputs",
        "t relative error (max)",
        "relative",
        figures,
        HUGE_SPHERE_T_REL,
        "c = |o - c|^2 - r^2 cancels: ~3 ulps of r^2 over c ~ 2 r h gives ~1e-10; 1e-8 leaves 100x",
        samples=n,
    )


def concentric_spheres(gap: float, mitsuba: bool = True) -> CaseRecord:
    """An inner sphere (listed first) of radius 1 - gap inside a unit sphere; first hit outer."""
    gen = rng(5)
    inner_r = f32_scalar(1.0 - gap)
    o = np.tile([0.0, 0.0, -5.0], (RAYS, 1))
    d = f32(unit(_disk_targets(gen, np.zeros(3), 0.95 * inner_r, RAYS) - o))
    objects = [Sphere((0.0, 0.0, 0.0), inner_r, MATTE), Sphere((0.0, 0.0, 0.0), 1.0, MATTE)]

    def score(t, prim):
        return percent(int(((prim != 1) | np.isnan(t)).sum()), len(t))

    figures = hit_figures(objects, o, d, score, INTERSECT_MODES, mitsuba)
    return CaseRecord(
        f"concentric-spheres-gap-{power_label(gap)}",
        f"sphere of radius {inner_r:.9g} (listed first) inside a unit sphere (gap "
        f"{1 - inner_r:.3g}), {RAYS} rays from 5 away aimed inside 0.95 of the inner radius",
        "by construction: every ray enters the outer sphere first",
        "wrong first hit",
        "% of rays",
        figures,
        samples=RAYS,
    )


# Tangent from the surface: integer points of a sphere of radius 9 (x^2 + y^2 +
# z^2 = 81) and of an infinite cylinder of radius 5 along z (x^2 + y^2 = 25),
# each with integer directions exactly perpendicular to the radius there. Then
# b = 0, l = r and disc = 0 exactly: the double root t = 0 (quadratic.h's q == 0),
# which the open range t > 0 leaves out, so every ray misses.
TANGENT_SPHERE_R = 9
TANGENT_CYLINDER_R = 5
TANGENT_CENTRE = (16.0, -8.0, 4.0)


def _integer_points(r: int, dims: int) -> np.ndarray:
    span = range(-r, r + 1)
    grid = np.array(np.meshgrid(*[span] * dims, indexing="ij")).reshape(dims, -1).T
    return grid[(grid**2).sum(1) == r * r].astype(float)


def _tangent_rays(points: np.ndarray, helpers: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Integer directions perpendicular to each radius: its cross products with `helpers`."""
    d = np.cross(points[:, None, :], helpers[None, :, :]).reshape(-1, 3)
    o = np.repeat(points, len(helpers), axis=0)
    keep = (d != 0).any(axis=1)
    return o[keep], d[keep]


def _combined(a: dict, b: dict) -> dict:
    return {k: None if a[k] is None else a[k] + b[k] for k in a}


def tangent_at_surface(mitsuba: bool = True) -> CaseRecord:
    """Rays from exact points of a sphere and a cylinder, exactly tangent there: all miss."""
    centre = np.asarray(TANGENT_CENTRE)
    helpers = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1], [1, -2, 3]], float)
    so, sd = _tangent_rays(_integer_points(TANGENT_SPHERE_R, 3), helpers)
    circle = _integer_points(TANGENT_CYLINDER_R, 2)
    ring = np.concatenate([np.c_[circle, np.full(len(circle), z)] for z in (-3.0, 0.0, 5.0)])
    co, cd = _tangent_rays(ring * [1, 1, 0], np.array([[0, 0, 1]], float))
    cd = np.concatenate([cd + [0, 0, dz] for dz in (-2.0, 0.0, 1.0)])
    co = np.tile(co + ring * [0, 0, 1], (3, 1))

    def score(t, prim):
        return float((np.isfinite(t) | np.isnan(t) | (prim >= 0)).sum())

    sphere = Sphere(tuple(centre), float(TANGENT_SPHERE_R), MATTE)
    cylinder = InfiniteCylinder("z", tuple(centre), float(TANGENT_CYLINDER_R), MATTE)
    figures = _combined(
        hit_figures([sphere], so + centre, sd, score, INTERSECT_MODES, mitsuba),
        hit_figures([cylinder], co + centre * [1, 1, 0], cd, score, INTERSECT_MODES, mitsuba),
    )
    n = len(so) + len(co)
    return CaseRecord(
        "tangent-at-surface",
        f"{len(so)} rays from integer points of a sphere of radius {TANGENT_SPHERE_R} and "
        f"{len(co)} from integer points of a cylinder of radius {TANGENT_CYLINDER_R} (along "
        "z), integer directions exactly perpendicular to the radius",
        "closed form: b = 0 and l = r exactly, the double root t = 0 is outside t > 0",
        "hits or NaN t",
        f"rays of {n}",
        figures,
        samples=n,
    )
