"""Finite stand-ins for the infinite primitives, sized so nobody can see the edge.

Mitsuba has no infinite plane or infinite cylinder, so each becomes a large
`rectangle` or `cylinder`. What a stand-in lacks is the part of the infinite
surface beyond its edge; seen from a point at height h above a plane, that part
lies within an angle atan(h / (distance to the edge)) of the horizon. The
stand-in is made large enough that this angle is under a quarter of a pixel
from the camera and from every finite object (where shadow and reflected rays
start), reaches under every light (so it shadows what the infinite surface
would), and is centred on the camera so its float32 coordinates stay small
where the image looks closely. Mitsuba recomputes a rectangle's hit point from
its corners, so that point carries an error of about half_size * 2^-24 along the
plane (measured: a 2048 rectangle against a 64 one changes plane pixels by
7.5e-5 relative on average); Mitsuba's cylinder shows no such error.

| quantity        | meaning                                                     |
|-----------------|-------------------------------------------------------------|
| `half_size`     | rectangle half-width, or cylinder half-length (scene units) |
| `centre`        | rectangle centre, or cylinder mid-point                     |
| `gap_pixels`    | widest angle the missing part spans, in camera pixels       |
| `capped`        | True when `MAX_HALF_SIZE` stopped the growth (gap too wide) |
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tracer.scene import (
    FiniteCylinder,
    InfiniteCylinder,
    Mesh,
    Plane,
    Scene,
    SceneObject,
    Sphere,
    Triangle,
    Vec3,
)

# The part of an infinite surface a stand-in lacks must span under this many
# pixels, so it can change a pixel's coverage by at most a quarter.
GAP_PIXELS_MAX = 0.25
# Smallest half-size: a stand-in is never smaller than this even when seen edge-on
# from a viewpoint in its own plane (h = 0 gives no lower bound otherwise).
MIN_HALF_SIZE = 100.0
# Largest half-size: DESIGN.md promises no clipping within 1e6 units, and beyond
# that float32 hit points (ulp 0.06 at 1e6) are no longer worth the area.
MAX_HALF_SIZE = 1.0e6
_AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}


@dataclass(frozen=True)
class StandIn:
    """The finite Mitsuba shape that stands for one infinite scene object."""

    object_index: int
    kind: str
    shape: str
    centre: Vec3
    half_size: float
    gap_pixels: float
    capped: bool


def pixel_angle(scene: Scene) -> float:
    """Angle one pixel spans across the width, in radians (fov / width)."""
    return math.radians(scene.camera.fov) / scene.camera.width


def _object_points(obj: SceneObject) -> list[np.ndarray]:
    """Corners of a finite object's bounding box; none for infinite objects."""
    if isinstance(obj, Sphere):
        c, r = np.asarray(obj.center), obj.radius
        return [c - r, c + r]
    if isinstance(obj, FiniteCylinder):
        r = obj.radius
        return [np.asarray(p) + s * r for p in (obj.p0, obj.p1) for s in (-1.0, 1.0)]
    if isinstance(obj, Triangle):
        return [np.asarray(v, dtype=float) for v in obj.vertices]
    if isinstance(obj, Mesh) and len(obj.vertices):
        return [obj.vertices.min(axis=0), obj.vertices.max(axis=0)]
    return []


def viewpoints(scene: Scene) -> np.ndarray:
    """Every point a camera, shadow or reflected ray may start from: (N, 3) float64.

    The camera (first) and the bounding-box corners of finite objects. Rays
    that start on an infinite surface itself see its edge at a grazing angle
    of zero height, so they add no requirement.
    """
    points = [np.asarray(scene.camera.position, dtype=float)]
    for obj in scene.objects:
        points += [np.asarray(p, dtype=float) for p in _object_points(obj)]
    return np.array(points)


def _lights(scene: Scene) -> np.ndarray:
    """Light positions: a stand-in must reach under them (to shadow them), no more."""
    return np.array([light.position for light in scene.lights], dtype=float).reshape(-1, 3)


def _required_half_size(heights: np.ndarray, offsets: np.ndarray, angle: float) -> float:
    """Half-size so that, from each viewpoint, the edge lies within `angle` of the horizon.

    A viewpoint at `height` from the surface and `offset` from the stand-in's
    centre (along it) sees the edge at distance half_size - offset.
    """
    return float(np.max(offsets + heights / math.tan(angle)))


def _gap_pixels(heights, offsets, half_size: float, pixel: float) -> float:
    room = np.maximum(half_size - offsets, 1e-30)
    return float(np.max(np.arctan(heights / room)) / pixel)


def _snap(size: float) -> float:
    """Round up to a power of two.

    Mitsuba recomputes a stand-in's hit point from its corners, so the point's
    float32 error grows with the size (about half_size * 2^-24, 1e-4 at 2048);
    a power-of-two size makes the scale exact and keeps the geometry, hence that
    rounding, the same when a light or an object moves a little.
    """
    return 2.0 ** math.ceil(math.log2(size))


def _size(heights, offsets, scene: Scene) -> tuple[float, float, bool]:
    pixel = pixel_angle(scene)
    need = _required_half_size(heights, offsets, GAP_PIXELS_MAX * pixel)
    half = min(_snap(max(need, MIN_HALF_SIZE)), MAX_HALF_SIZE)
    return half, _gap_pixels(heights, offsets, half, pixel), need > MAX_HALF_SIZE


def plane_stand_in(scene: Scene, index: int, plane: Plane) -> StandIn:
    """The `rectangle` for an infinite plane, centred below the camera."""
    length = float(np.linalg.norm(plane.normal))
    n, d = np.asarray(plane.normal) / length, plane.d / length
    points = viewpoints(scene)
    lights = _lights(scene)
    heights = np.concatenate([np.abs(points @ n + d), np.zeros(len(lights))])
    centre = points[0] - (points[0] @ n + d) * n
    along = np.concatenate([points, lights]) - centre
    along -= np.outer(along @ n, n)
    half, gap, capped = _size(heights, np.linalg.norm(along, axis=1), scene)
    return StandIn(index, plane.kind, "rectangle", tuple(centre.tolist()), half, gap, capped)


def cylinder_stand_in(scene: Scene, index: int, cyl: InfiniteCylinder) -> StandIn:
    """The finite `cylinder` for an infinite one, its middle level with the camera."""
    axis = np.asarray(_AXES[cyl.axis])
    points = viewpoints(scene)
    base = np.asarray(cyl.center, dtype=float)
    centre = base + ((points[0] - base) @ axis) * axis
    rel = np.concatenate([points, _lights(scene)]) - centre
    offsets = np.abs(rel @ axis)
    radial = np.linalg.norm(rel - np.outer(rel @ axis, axis), axis=1)
    # The far side of the surface is at most radial + radius away across the axis.
    across = np.where(np.arange(len(rel)) < len(points), radial + cyl.radius, 0.0)
    half, gap, capped = _size(across, offsets, scene)
    return StandIn(index, cyl.kind, "cylinder", tuple(centre.tolist()), half, gap, capped)


def stand_ins(scene: Scene) -> list[StandIn]:
    """The stand-in of every infinite object of `scene`, in object order.

    Examples
    --------
    >>> [s.half_size for s in stand_ins(scene)]  # doctest: +SKIP
    [3260.1]
    """
    out = []
    for index, obj in enumerate(scene.objects):
        if isinstance(obj, Plane):
            out.append(plane_stand_in(scene, index, obj))
        elif isinstance(obj, InfiniteCylinder):
            out.append(cylinder_stand_in(scene, index, obj))
    return out


def axis_vector(axis: str) -> np.ndarray:
    """Unit vector of an axis name "x", "y" or "z"."""
    return np.asarray(_AXES[axis])


def farthest_distance(scene: Scene) -> float:
    """Distance from the camera to the farthest point of any object or stand-in."""
    camera = np.asarray(scene.camera.position, dtype=float)
    points = np.concatenate([viewpoints(scene), _lights(scene)])
    far = float(np.max(np.linalg.norm(points - camera, axis=1)))
    for s in stand_ins(scene):
        # A rectangle's corner lies sqrt(2) half-sizes from its centre; a
        # cylinder's end cap rim lies a half-size along plus a radius across.
        reach = math.sqrt(2.0) * s.half_size + float(np.linalg.norm(np.asarray(s.centre) - camera))
        obj = scene.objects[s.object_index]
        if isinstance(obj, InfiniteCylinder):
            reach += obj.radius
        far = max(far, reach)
    return far
