"""Cylinder cases: rays parallel to the axis, thin cylinders, and a capped cylinder
seen end-on and as an occluder.

The tutorial's cylinder is the sphere's quadratic with the axis' terms
removed, so a ray parallel to the axis has A = 0 and its roots are 0/0 = NaN,
which its range test lets through as a hit. Thin cylinders (radius 1e-4 ..
1e-6) are the far-sphere problem across the axis. End-on rays from the p0 side
meet both caps; only the nearer one is the hit.
"""

from __future__ import annotations

import numpy as np

from tracer.scene import FiniteCylinder, InfiniteCylinder, Plane

from . import exact
from .inputs import f32, f32_scalar, rng, unit
from .measure import hit_figures, shadow_figures
from .record import INTERSECT_MODES, SPAWN_MODES, TRACER, CaseRecord, percent, power_label
from .scenes import MATTE

RAYS = 3000
EPS64 = 2.0**-52
# As for spheres: rays this many ulps of distance/radius from tangency are left out.
TANGENCY_BAND_ULPS = 64.0
# Mitsuba's stand-in for the infinite cylinders: far beyond every ray's reach.
STANDIN = 1e3
# A hit within this of the cap's t is the cap (a few float32 ulps at t ~ 1, so
# Mitsuba's float32 t counts too); any other answer is a miss or a false hit.
CAP_T_ABS = 1e-6
# Thin cylinders: Mitsuba's stand-in reaches past every ray (|y| <= 1 at the
# axis) but no further, since a long thin `cylinder` loses precision in float32.
THIN_STANDIN = 2.0


def parallel_infinite(mitsuba: bool = True) -> CaseRecord:
    """Rays along +-y, inside and outside a unit cylinder along y."""
    gen = rng(70)
    r = np.where(np.arange(RAYS) % 2 == 0, gen.uniform(0, 0.9, RAYS), gen.uniform(1.1, 3, RAYS))
    phi = gen.uniform(0, 2 * np.pi, RAYS)
    o = f32(np.stack([r * np.cos(phi), gen.uniform(-5, 5, RAYS), r * np.sin(phi)], 1))
    d = np.zeros((RAYS, 3))
    d[:, 1] = np.where(np.arange(RAYS) % 4 < 2, 1.0, -1.0)

    def score(t, prim):
        return float((np.isfinite(t) | np.isnan(t) | (prim >= 0)).sum())

    cyl = InfiniteCylinder("y", (0.0, 0.0, 0.0), 1.0, MATTE)
    figures = hit_figures([cyl], o, d, score, INTERSECT_MODES, mitsuba, standin_size=STANDIN)
    return CaseRecord(
        "cylinder-parallel-to-axis",
        f"infinite unit cylinder along y, {RAYS} rays along +-y, half inside it, half outside",
        "closed form: a ray parallel to the axis never crosses the side",
        "hits or NaN t",
        f"rays of {RAYS}",
        figures,
        samples=RAYS,
    )


def parallel_capped(mitsuba: bool = True) -> CaseRecord:
    """Rays along +-y inside a capped finite cylinder: each must hit the cap ahead exactly."""
    gen = rng(71)
    r = gen.uniform(0, 0.9, RAYS)
    phi = gen.uniform(0, 2 * np.pi, RAYS)
    o = f32(np.stack([r * np.cos(phi), gen.uniform(-0.9, 0.9, RAYS), r * np.sin(phi)], 1))
    up = np.arange(RAYS) % 2 == 0
    d = np.zeros((RAYS, 3))
    d[:, 1] = np.where(up, 1.0, -1.0)
    truth = np.where(up, 1.0 - o[:, 1], o[:, 1] + 1.0)

    def score(t, prim):
        return float((~(np.abs(t - truth) <= CAP_T_ABS) | (prim != 0)).sum())

    cyl = FiniteCylinder((0.0, -1.0, 0.0), (0.0, 1.0, 0.0), 1.0, True, MATTE)
    figures = hit_figures([cyl], o, d, score, (TRACER,), mitsuba)
    figures["tutorial"] = None  # finite cylinders have no tutorial version
    return CaseRecord(
        "capped-cylinder-parallel-to-axis",
        f"capped finite unit cylinder y in [-1, 1], {RAYS} rays along +-y from inside it",
        "closed form: the cap ahead, at t = 1 - o_y or o_y + 1",
        f"rays missing the cap or |t error| > {CAP_T_ABS:g}",
        f"rays of {RAYS}",
        figures,
        samples=RAYS,
    )


def thin_cylinder(radius: float, mitsuba: bool = True) -> CaseRecord:
    """Rays from 10 away across an infinite cylinder (axis y) of `radius`."""
    gen = rng(72)
    rad = f32_scalar(radius)
    target = np.stack([gen.uniform(-2, 2, RAYS) * rad, gen.uniform(-1, 1, RAYS), np.zeros(RAYS)], 1)
    o = np.tile([0.0, 0.0, -10.0], (RAYS, 1))
    d = f32(unit(target - o))
    truth = exact.cylinder_hits(o, d, 1, (0.0, 0.0, 0.0), rad)
    keep = np.array([h.closeness > TANGENCY_BAND_ULPS * EPS64 * 10.0 / rad for h in truth])
    expect = np.array([h.hits for h in truth])[keep]
    o, d = o[keep], d[keep]

    def score(t, prim):
        wrong = (np.isfinite(t) & (prim == 0)) != expect
        return percent(int((wrong | np.isnan(t)).sum()), len(t))

    cyl = InfiniteCylinder("y", (0.0, 0.0, 0.0), rad, MATTE)
    figures = hit_figures([cyl], o, d, score, INTERSECT_MODES, mitsuba, standin_size=THIN_STANDIN)
    return CaseRecord(
        f"thin-cylinder-{power_label(radius)}",
        f"infinite cylinder along y of radius {rad:.3g}, {RAYS} rays from 10 away aimed "
        "across +-2 radii",
        "exact (100-digit decimal) discriminant across the axis on the float32 inputs",
        "wrong hit/miss",
        "% of rays",
        figures,
        samples=int(keep.sum()),
        excluded=int((~keep).sum()),
    )


# End-on: the capped cylinder of `parallel_capped` seen from outside through each
# cap. Every ray is aimed at a dyadic point of a cap within END_ON_RADIUS of the
# axis from 2 |d| before it (so t = 2 exactly), its direction (dx, +-1, dz) with
# |dx|, |dz| <= END_ON_TILT: it leaves through the far cap (lateral drift over the
# height 2 is at most 2 * sqrt(2) * 1/8 < 0.4), so the far cap is also in its
# path and only the nearer one is the answer.
END_ON_RADIUS = 0.5
END_ON_TILT = 0.125
END_ON_T = 2.0


def end_on_capped(mitsuba: bool = True) -> CaseRecord:
    """Rays entering a capped cylinder through either cap: t = 2 at the nearer cap."""
    gen = rng(73)
    k = np.round(gen.uniform(-1, 1, size=(RAYS, 2)) * END_ON_RADIUS / np.sqrt(2) * 256) / 256
    from_p0 = np.arange(RAYS) % 2 == 0  # below p0 = (0, -1, 0), going up
    cap_y = np.where(from_p0, -1.0, 1.0)
    target = np.stack([k[:, 0], cap_y, k[:, 1]], 1)
    tilt = np.round(gen.uniform(-1, 1, size=(RAYS, 2)) * END_ON_TILT * 64) / 64
    tilt[: RAYS // 4] = 0.0  # a quarter exactly along the axis
    d = np.stack([tilt[:, 0], np.where(from_p0, 1.0, -1.0), tilt[:, 1]], 1)
    o = target - END_ON_T * d  # exact: dyadic numbers of a few bits

    def score(t, prim):
        return float((~(np.abs(t - END_ON_T) <= CAP_T_ABS) | (prim != 0)).sum())

    cyl = FiniteCylinder((0.0, -1.0, 0.0), (0.0, 1.0, 0.0), 1.0, True, MATTE)
    figures = hit_figures([cyl], o, d, score, (TRACER,), mitsuba)
    figures["tutorial"] = None  # finite cylinders have no tutorial version
    return CaseRecord(
        "capped-cylinder-end-on",
        f"capped finite unit cylinder y in [-1, 1], {RAYS} rays from outside through either "
        f"cap (half from the p0 side), within {END_ON_RADIUS} of the axis, tilts <= "
        f"{END_ON_TILT}, a quarter along the axis",
        "closed form: the nearer cap at t = 2 (each ray starts 2 |d| before its cap point)",
        f"rays missing the nearer cap or |t error| > {CAP_T_ABS:g}",
        f"rays of {RAYS}",
        figures,
        samples=RAYS,
    )


# A capped cylinder (y in [-1, 1], radius 1) between a floor at y = -2 and a light
# at (0, 3, 0). A floor point within SHADOWED_HALF of the axis sees the light
# through both caps (its segment is within 0.71 * 4/5 < 1 of the axis at the caps):
# shadowed. One beyond LIT_FROM sees it past the cylinder (at y = -1 the segment is
# 4 * 4/5 > 1 from the axis, at y = 1 4 * 2/5 > 1): lit.
CAPPED_LIGHT = (0.0, 3.0, 0.0)
CAPPED_FLOOR_Y = -2.0
SHADOWED_HALF = 0.5
LIT_FROM = 4.0


def capped_occluder(mitsuba: bool = True) -> CaseRecord:
    """Floor points under a capped cylinder are shadowed through its caps; far ones are lit."""
    gen = rng(74)
    half = RAYS // 2
    near = gen.uniform(-SHADOWED_HALF, SHADOWED_HALF, size=(half, 2))
    r = gen.uniform(LIT_FROM, 2 * LIT_FROM, size=RAYS - half)
    phi = gen.uniform(0, 2 * np.pi, size=RAYS - half)
    far = np.stack([r * np.cos(phi), r * np.sin(phi)], 1)
    xz = np.concatenate([near, far])
    points = np.stack([xz[:, 0], np.full(RAYS, CAPPED_FLOOR_Y), xz[:, 1]], 1)
    o = f32(points + [0.0, 0.5, 0.0])
    d = np.tile([0.0, -1.0, 0.0], (RAYS, 1))
    shadowed = np.arange(RAYS) < half
    lights = np.tile(CAPPED_LIGHT, (RAYS, 1))

    def score(verdict):
        return percent(int((verdict != shadowed.astype(int)).sum()), len(verdict))

    objects = [
        Plane((0.0, 1.0, 0.0), -CAPPED_FLOOR_Y, MATTE),
        FiniteCylinder((0.0, -1.0, 0.0), (0.0, 1.0, 0.0), 1.0, True, MATTE),
    ]
    figures = shadow_figures(objects, o, d, lights, score, SPAWN_MODES, mitsuba, standin_size=32.0)
    return CaseRecord(
        "capped-cylinder-occluder",
        f"capped unit cylinder y in [-1, 1] over a floor y = -2, light at (0, 3, 0); {half} "
        f"floor points within {SHADOWED_HALF} of the axis, {RAYS - half} beyond {LIT_FROM}",
        "by construction: the near points' segments cross both caps, the far ones pass "
        "beside the cylinder",
        "wrong shadow verdicts",
        "% of points",
        figures,
        samples=RAYS,
    )
