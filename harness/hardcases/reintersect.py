"""pbrt-v4's re-intersection protocol, through `shadow_query`.

For each of `CONFIGS` random instances of a primitive (scale r = 10^U(-4, 4),
translation with components +-10^U(-4, 4)), one camera ray comes down the
normal onto a point of it, and `DIRECTIONS` lights are placed at 100 r along
random directions of the outer hemisphere there (n . w >= `MIN_COS`). The
primitive is convex (sphere, cylinders from outside) or flat, so none of the
shadow rays may hit it again: every answer must be "lit". Inputs are float64
(the tracer's own precision); Mitsuba (float32) runs only the instances that
float32 resolves (`resolvable`).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

import tracer
from tracer.scene import FiniteCylinder, InfiniteCylinder, Plane, SceneObject, Sphere, Triangle

from .inputs import hemisphere_directions, random_directions, rng, tangent_frame, unit
from .measure import mitsuba_scene
from .record import MITSUBA, SPAWN_MODES, CaseRecord, numerics_of, per_million
from .scenes import MATTE, scene_of

CONFIGS = 30
DIRECTIONS = 1000
# Lights this many r from the point, at least MIN_COS off the tangent plane:
# 0.1 r in front of it, far beyond any rounding of the point (1e-12 r..).
LIGHT_DISTANCE = 100.0
MIN_COS = 1e-3
# float32 resolves an instance when ulp(|translation|) is under this fraction
# of its scale (then the rounding moves the point by < 1e-3 r << 0.1 r).
RESOLVE = 1e-3
_AXES = ("x", "y", "z")

Instance = tuple[SceneObject, np.ndarray, np.ndarray]  # object, point on it, outward normal


def _sphere(gen, r, t) -> Instance:
    n = random_directions(gen, 1)[0]
    return Sphere(tuple(t), r, MATTE), t + r * n, n


def _infinite_cylinder(gen, r, t) -> Instance:
    axis = int(gen.integers(3))
    n = random_directions(gen, 1)[0]
    n[axis] = 0.0
    n = unit(n[None])[0]
    return InfiniteCylinder(_AXES[axis], tuple(t), r, MATTE), t + r * n, n


def _finite_cylinder(gen, r, t) -> Instance:
    a = random_directions(gen, 1)[0]
    n = unit(tangent_frame(a[None])[0])[0]
    cyl = FiniteCylinder(tuple(t - 2 * r * a), tuple(t + 2 * r * a), r, False, MATTE)
    return cyl, t + r * n, n


def _triangle(gen, r, t) -> Instance:
    v = t + r * random_directions(gen, 3)
    n = unit(np.cross(v[1] - v[0], v[2] - v[0])[None])[0]
    side = 1.0 if gen.uniform() < 0.5 else -1.0  # either face
    return Triangle(tuple(map(tuple, v)), MATTE), v.mean(axis=0), side * n


def _plane(gen, r, t) -> Instance:
    n = random_directions(gen, 1)[0]
    return Plane(tuple(n), float(-n @ t), MATTE), t, n


SHAPES: dict[str, Callable] = {
    "sphere": _sphere,
    "cylinder-infinite": _infinite_cylinder,
    "cylinder-finite": _finite_cylinder,
    "triangle": _triangle,
    "plane": _plane,
}


def resolvable(translation: np.ndarray, scale: float) -> bool:
    """Whether float32 represents an instance finely enough for Mitsuba's figure."""
    return float(np.abs(translation).max()) * 2.0**-23 <= RESOLVE * scale


def _queries(gen, make) -> tuple[SceneObject, np.ndarray, np.ndarray, np.ndarray, bool]:
    r = 10.0 ** gen.uniform(-4, 4)
    t = gen.choice([-1.0, 1.0], size=3) * 10.0 ** gen.uniform(-4, 4, size=3)
    obj, p, n = make(gen, r, t)
    o = np.tile(p + r * n, (DIRECTIONS, 1))
    d = np.tile(-n, (DIRECTIONS, 1))
    w, _ = hemisphere_directions(gen, np.tile(n, (DIRECTIONS, 1)), MIN_COS)
    return obj, o, d, p + LIGHT_DISTANCE * r * w, resolvable(t, r)


def reintersect(shape: str, mitsuba: bool = True) -> CaseRecord:
    """Shadow rays from random instances of `shape` that hit it again, per million."""
    gen = rng(90 + list(SHAPES).index(shape))
    columns = [*SPAWN_MODES, MITSUBA] if mitsuba else list(SPAWN_MODES)
    hits = dict.fromkeys(columns, 0)
    again = dict.fromkeys(columns, 0)
    for _ in range(CONFIGS):
        obj, o, d, lights, fine = _queries(gen, SHAPES[shape])
        for column in columns:
            if column == MITSUBA:
                if not fine:
                    continue
                verdict = mitsuba_scene([obj], standin_size=1e6).shadow(o, d, lights)
            else:
                verdict = tracer.shadow_query(
                    scene_of([obj]), o, d, lights, numerics=numerics_of(column)
                )
            hits[column] += int((verdict >= 0).sum())
            again[column] += int((verdict == 1).sum())
    figures: dict[str, float | None] = {c: per_million(again[c], hits[c]) for c in columns}
    figures.setdefault(MITSUBA, None)
    total = CONFIGS * DIRECTIONS
    missed = ", ".join(f"{c} {total - hits[c]}" for c in SPAWN_MODES)
    notes = [
        f"camera rays that missed (of {total}): {missed}",
        f"Mitsuba ran the {hits.get(MITSUBA, 0) // DIRECTIONS} instances float32 resolves",
    ]
    if shape == "cylinder-finite":
        notes.append(
            "finite cylinders have no tutorial intersection: the tutorial columns "
            "differ only in their offsets"
        )
    return CaseRecord(
        f"reintersect-{shape}",
        f"{CONFIGS} random {shape}s (scale and translation 1e-4..1e4), {DIRECTIONS} shadow rays "
        "each to lights on the outer hemisphere at 100 scales",
        "by construction: a convex or flat surface does not occlude its own outer hemisphere",
        "shadow rays hitting the surface again",
        "per million shadow rays (of those whose camera ray hit)",
        figures,
        samples=hits[SPAWN_MODES[0]],
        notes=tuple(notes),
    )
