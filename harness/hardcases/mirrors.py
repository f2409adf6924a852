"""Rays trapped inside a mirror sphere and a mirror cylinder: none may escape.

Every ray starts strictly inside a closed mirror (a sphere, or an infinite
cylinder with the ray not parallel to its axis), so by construction it reflects
forever: `bounce_query` must return `max_bounces` for every ray. A spawned ray
that starts outside the surface, or skips the surface it leaves (the
tutorial's index skip, which cannot see a concave surface again), escapes.
"""

from __future__ import annotations

import numpy as np

from tracer.scene import InfiniteCylinder, Sphere

from .inputs import f32, f32_scalar, random_directions, rng, unit
from .measure import bounce_figures
from .record import SPAWN_MODES, CaseRecord, per_million, power_label
from .scenes import MIRROR

RAYS = 4000
BOUNCES = 64
# Largest |direction . axis| for the cylinder's rays: keeps the path along the
# axis within 64 * 2 r / sqrt(1 - 0.9^2) ~ 300 r, inside Mitsuba's stand-in.
MAX_AXIAL = 0.9
# Mitsuba's cylinder stand-in: half-length in radii, far beyond any path above.
CYLINDER_STANDIN_RADII = 1e4

_TRUTH = "by construction: a ray inside a closed mirror never escapes"


def _inside_points(gen, n: int, fraction: float) -> np.ndarray:
    """Uniform points in a ball of radius `fraction` around the origin."""
    return random_directions(gen, n) * (fraction * gen.uniform(size=(n, 1)) ** (1 / 3))


def _escapes(counts: np.ndarray) -> float:
    return per_million(int((counts < BOUNCES).sum()), len(counts))


def mirror_sphere(offset: float, mitsuba: bool = True) -> CaseRecord:
    """Rays from inside a unit mirror sphere whose centre is `offset` from the origin."""
    gen = rng(10)
    centre = f32(np.array([offset, 0.5 * offset, 0.0]))
    o = f32(centre + _inside_points(gen, RAYS, 0.9))
    d = f32(random_directions(gen, RAYS))
    sphere = Sphere(tuple(centre), 1.0, MIRROR)
    figures = bounce_figures([sphere], o, d, BOUNCES, _escapes, SPAWN_MODES, mitsuba)
    return CaseRecord(
        f"mirror-sphere-inside-at-{power_label(offset)}",
        f"{RAYS} random rays from inside a unit mirror sphere centred {offset:g} from the "
        f"origin, {BOUNCES} bounces each",
        _TRUTH,
        "rays escaping",
        "per million rays",
        figures,
        samples=RAYS,
    )


def mirror_cylinder(radius: float, mitsuba: bool = True) -> CaseRecord:
    """Rays from inside an infinite mirror cylinder (axis y) of `radius`."""
    gen = rng(11)
    r = f32_scalar(radius)
    o = f32(_inside_points(gen, RAYS, 0.9 * r))
    d = random_directions(gen, RAYS)
    d[:, 1] = np.clip(d[:, 1], -MAX_AXIAL, MAX_AXIAL)
    d = f32(unit(d))
    cyl = InfiniteCylinder("y", (0.0, 0.0, 0.0), r, MIRROR)
    figures = bounce_figures(
        [cyl],
        o,
        d,
        BOUNCES,
        _escapes,
        SPAWN_MODES,
        mitsuba,
        standin_size=CYLINDER_STANDIN_RADII * r,
    )
    return CaseRecord(
        f"mirror-cylinder-inside-r-{power_label(radius)}",
        f"{RAYS} random rays (|d.y| <= {MAX_AXIAL}) from inside an infinite mirror cylinder "
        f"of radius {r:g} along y, {BOUNCES} bounces each",
        _TRUTH,
        "rays escaping",
        "per million rays",
        figures,
        samples=RAYS,
    )
