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


def sphere_rays(offset: float) -> tuple[Sphere, np.ndarray, np.ndarray]:
    """The unit mirror sphere centred `offset` from the origin and the rays inside it."""
    gen = rng(10)
    centre = f32(np.array([offset, 0.5 * offset, 0.0]))
    o = f32(centre + _inside_points(gen, RAYS, 0.9))
    d = f32(random_directions(gen, RAYS))
    return Sphere(tuple(centre), 1.0, MIRROR), o, d


def cylinder_rays(
    radius: float, length: float = 1.0
) -> tuple[InfiniteCylinder, np.ndarray, np.ndarray]:
    """The infinite mirror cylinder (axis y) of `radius` and the rays inside it, their
    directions `length` long (a power of two keeps them exact)."""
    gen = rng(11)
    r = f32_scalar(radius)
    o = f32(_inside_points(gen, RAYS, 0.9 * r))
    d = random_directions(gen, RAYS)
    d[:, 1] = np.clip(d[:, 1], -MAX_AXIAL, MAX_AXIAL)
    d = f32(unit(d)) * length
    return InfiniteCylinder("y", (0.0, 0.0, 0.0), r, MIRROR), o, d


def chords(o: np.ndarray, d: np.ndarray, centre, radius: float, across=(0, 1, 2)) -> np.ndarray:
    """Each ray's chord length in t (the t between two successive reflections).

    Reflection in a sphere keeps a ray's distance p from the centre, and in a
    cylinder its distance from the axis and its angle to it (`across`: the
    coordinates across the axis), so every chord of a trapped ray has the same
    length, 2 sqrt(r^2 - p^2) / |d across|.
    """
    k = list(across)
    f, w = (o - np.asarray(centre, dtype=float))[:, k], d[:, k]
    a = np.einsum("ij,ij->i", w, w)
    b = np.einsum("ij,ij->i", f, w)
    p2 = np.einsum("ij,ij->i", f, f) - b * b / a
    return 2.0 * np.sqrt(radius * radius - p2) / np.sqrt(a)


def _length_label(length: float) -> str:
    return "" if length == 1.0 else f"-d-{length:g}"


def mirror_sphere(offset: float, mitsuba: bool = True) -> CaseRecord:
    """Rays from inside a unit mirror sphere whose centre is `offset` from the origin."""
    sphere, o, d = sphere_rays(offset)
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


def mirror_cylinder(radius: float, mitsuba: bool = True, length: float = 1.0) -> CaseRecord:
    """Rays from inside an infinite mirror cylinder (axis y) of `radius`, directions
    `length` long: a fixed epsilon is a distance, so it must not depend on `length`."""
    cyl, o, d = cylinder_rays(radius, length)
    r = cyl.radius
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
        f"mirror-cylinder-inside-r-{power_label(radius)}" + _length_label(length),
        f"{RAYS} random rays (|d.y| <= {MAX_AXIAL}, |d| = {length:g}) from inside an infinite "
        f"mirror cylinder of radius {r:g} along y, {BOUNCES} bounces each",
        _TRUTH,
        "rays escaping",
        "per million rays",
        figures,
        samples=RAYS,
    )
