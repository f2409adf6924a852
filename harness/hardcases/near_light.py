"""An occluder next to the light: the shadow must not be lost.

A light at the origin, a floor at y = -1 under it, and a small sphere on the
axis at a fraction f of the way from the light to the floor (radius f / 2, so
the light stays outside it). Camera rays come straight down onto floor points
within `SPREAD` of the axis; every segment from such a point to the light
passes within f * SPREAD * sqrt(2) < f / 2 of the sphere's centre, so every
point is in shadow (by construction, margin checked). A shadow test that ends
its segment a fixed fraction short of the light (Mitsuba's ShadowEpsilon)
loses occluders closer than that fraction.
"""

from __future__ import annotations

import numpy as np

from tracer.scene import Plane, Sphere

from .inputs import f32, f32_scalar, rng
from .measure import shadow_figures
from .record import SPAWN_MODES, CaseRecord, percent, power_label
from .scenes import MATTE

POINTS = 2000
# Floor points lie within this half-width of the axis (|x|, |z| <= SPREAD).
SPREAD = 0.2
# Each segment must pass the occluder's centre within this fraction of its
# radius: the float32 rounding of centre and radius cannot undo the shadow.
MARGIN = 0.75
# Mitsuba's floor stand-in half-size (the suite's tiled plane mesh).
STANDIN = 16.0
FLOOR_Y = -1.0
LIGHT = (0.0, 0.0, 0.0)


def occluder(fraction: float) -> Sphere:
    """The occluding sphere at `fraction` of the light-to-floor distance."""
    return Sphere((0.0, f32_scalar(-fraction), 0.0), f32_scalar(fraction / 2), MATTE)


def floor() -> Plane:
    """The floor y = -1, facing the light."""
    return Plane((0.0, 1.0, 0.0), -FLOOR_Y, MATTE)


def _passes_within(points: np.ndarray, ball: Sphere) -> np.ndarray:
    """Distance from the ball's centre to each segment point -> light, over its radius."""
    c = np.asarray(ball.center)
    seg = np.asarray(LIGHT) - points
    s = np.clip(np.einsum("ij,ij->i", c - points, seg) / np.einsum("ij,ij->i", seg, seg), 0, 1)
    return np.linalg.norm(points + s[:, None] * seg - c, axis=1) / ball.radius


def occluder_near_light(fraction: float, mitsuba: bool = True) -> CaseRecord:
    """Missed shadows with the occluder at `fraction` of the distance from the light."""
    gen = rng(80)
    xz = gen.uniform(-SPREAD, SPREAD, size=(POINTS, 2))
    points = np.stack([xz[:, 0], np.full(POINTS, FLOOR_Y), xz[:, 1]], 1)
    o = f32(points + [0.0, 0.5, 0.0])
    d = np.tile([0.0, -1.0, 0.0], (POINTS, 1))
    ball = occluder(fraction)
    if not (_passes_within(f32(points), ball) < MARGIN).all():
        raise AssertionError("a floor point's segment misses the occluder")
    lights = np.tile(LIGHT, (POINTS, 1))

    def score(verdict):
        return percent(int((verdict != 1).sum()), len(verdict))

    figures = shadow_figures(
        [floor(), ball], o, d, lights, score, SPAWN_MODES, mitsuba, standin_size=STANDIN
    )
    return CaseRecord(
        f"occluder-near-light-{power_label(fraction)}",
        f"light at the origin, floor y = -1, sphere of radius {fraction / 2:g} centred "
        f"{fraction:g} below the light; {POINTS} floor points within {SPREAD} of the axis",
        f"by construction: every segment passes within {MARGIN} radii of the sphere's centre",
        "shadows missed",
        "% of points",
        figures,
        samples=POINTS,
    )
