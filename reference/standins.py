"""Finite stand-ins for the infinite primitives, sized so nobody can see the edge.

Mitsuba has no infinite plane or infinite cylinder, so each becomes a large
finite shape. What a stand-in lacks is the part of the infinite surface beyond
its edge; seen from a point at height h above a plane, that part lies within an
angle atan(h / (distance to the edge)) of the horizon. The stand-in is made
large enough that this angle is under a quarter of a pixel from the camera and
from every finite object (where shadow and reflected rays start), and reaches
under every light (so it shadows what the infinite surface would).

Plane: a tiled mesh, not one `rectangle` (a departure from the plain mapping,
which would use one; README's "Mitsuba stand-ins"). Mitsuba recomputes a triangle's
hit point from its vertices in float32, p = b0 p0 + b1 p1 + b2 p2, so the point
is off the surface by up to a few |vertex| * 2^-24, and Embree's own ray-triangle
test errs in proportion to the vertices' distance too; Mitsuba's ray offset is
only (1 + max|p|) * 1500 * 2^-24. One 4096-unit rectangle under the camera
(the former stand-in) puts hit points near the world origin up to 2.4e-4 off
the surface, where the offset is 9e-5: shadow rays start below the surface and
the lit plane speckles with false self-shadow (scenes/plane-abcd.toml: 6% of
pixels at 16 spp; 14% with Embree's default, non-robust test). So the plane is
tiled: 2 x 2 square tiles of side `tile_size` around the point of the plane
nearest the world origin (`centre`), then rings of 12 tiles, each ring's tiles
twice the size of the last, out to `half_size`. A tile in a ring at distance R
from the centre has vertices within 2.9 R of it, so |vertex| / (1 + |p|) stays
under 7 on every tile and the hit error a few percent of the offset
everywhere. Tiles share exact float32 vertices (one mesh, no T-junctions: a
tile's edge that meets two smaller tiles carries their shared corner), and the
scene asks Embree for robust intersections, which are watertight along shared
edges (without them 10% of rays aimed exactly at an edge slip through). At a
vertex itself even robust Embree lets about 1 in 1000 rays aimed within 1e-7
relative of it through, as in any Mitsuba mesh.

Infinite cylinder: one long `cylinder`. Mitsuba's cylinder takes its hit point
from the ray, p = o + t d, whose error is a few ulps of |p|, far inside the
offset; its length adds no error (measured: no false self-shadow at 8192).

| quantity        | meaning                                                     |
|-----------------|-------------------------------------------------------------|
| `half_size`     | plane mesh half-width, or cylinder half-length (scene units)|
| `centre`        | plane tiling centre, or cylinder mid-point                  |
| `gap_pixels`    | widest angle the missing part spans, in camera pixels       |
| `capped`        | True when `MAX_HALF_SIZE` stopped the growth (gap too wide) |
| `tile_size`     | side of the smallest (centre) tiles; 0 for a cylinder       |
| `rings`         | rings of doubling tiles around the centre 2 x 2; 0 untiled  |
| `tiles`         | square tiles in all (4 + 12 per ring); 1 for a cylinder     |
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
# pixels. The project's design allowed a quarter, but a quarter-pixel gap at the horizon
# changes the coverage of a whole row of pixels by up to a quarter (sky for
# floor): measured Delta E mean +0.015 on scenes/mirror-sphere.toml at a gap
# of 0.15. The tiled plane and the cylinder cost no precision for their size,
# so the gap is held to 1/64 pixel (about 16x the size: 4 more rings of tiles).
GAP_PIXELS_MAX = 1.0 / 64.0
# Smallest half-size: a stand-in is never smaller than this even when seen edge-on
# from a viewpoint in its own plane (h = 0 gives no lower bound otherwise).
MIN_HALF_SIZE = 100.0
# Largest half-size: the model clips nothing within 1e6 units (docs/scene-format.md), and beyond
# that float32 hit points (ulp 0.06 at 1e6) are no longer worth the area.
MAX_HALF_SIZE = 1.0e6
# Side of a plane stand-in's centre tiles (or the plane's distance from the
# origin, if larger): at 1 the vertices near the origin are within 1.5 of it.
TILE_SIZE_MIN = 1.0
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
    tile_size: float = 0.0
    rings: int = 0
    tiles: int = 1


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

    A power-of-two size makes the tiling's ring sizes exact binary fractions
    and keeps the geometry, hence its float32 rounding, the same when a light
    or an object moves a little.
    """
    return 2.0 ** math.ceil(math.log2(size))


def _size(heights, offsets, scene: Scene) -> tuple[float, float, bool]:
    pixel = pixel_angle(scene)
    need = _required_half_size(heights, offsets, GAP_PIXELS_MAX * pixel)
    half = min(_snap(max(need, MIN_HALF_SIZE)), MAX_HALF_SIZE)
    return half, _gap_pixels(heights, offsets, half, pixel), need > MAX_HALF_SIZE


def _unit_plane(plane: Plane) -> tuple[np.ndarray, float]:
    length = float(np.linalg.norm(plane.normal))
    return np.asarray(plane.normal, dtype=float) / length, plane.d / length


def ring_levels(tile_size: float, half_size: float) -> list[float]:
    """Half-widths of the centre square and of each ring: doubling, the last clamped.

    Examples
    --------
    >>> ring_levels(1.0, 8.0)
    [1.0, 2.0, 4.0, 8.0]
    >>> ring_levels(1.0, 100.0)[-2:]
    [64.0, 100.0]
    """
    levels = [min(tile_size, half_size)]
    while levels[-1] < half_size:
        levels.append(min(2.0 * levels[-1], half_size))
    return levels


def plane_stand_in(scene: Scene, index: int, plane: Plane) -> StandIn:
    """The tiled mesh for an infinite plane, centred on its point nearest the origin."""
    n, d = _unit_plane(plane)
    points = viewpoints(scene)
    lights = _lights(scene)
    heights = np.concatenate([np.abs(points @ n + d), np.zeros(len(lights))])
    # Mitsuba's ray offset grows with |p|, so precision matters most near the
    # world origin: the tiling is finest there.
    centre = -d * n
    along = np.concatenate([points, lights]) - centre
    along -= np.outer(along @ n, n)
    half, gap, capped = _size(heights, np.linalg.norm(along, axis=1), scene)
    tile = min(_snap(max(TILE_SIZE_MIN, abs(d))), half)
    rings = len(ring_levels(tile, half)) - 1
    return StandIn(index, plane.kind, "mesh", tuple(centre.tolist()), half, gap, capped,
                   tile, rings, 4 + 12 * rings)  # fmt: skip


def plane_tiles(stand: StandIn) -> list[tuple[float, float, float, float]]:
    """The square tiles (u0, v0, u1, v1) of a plane stand-in, in its own (u, v) frame.

    The centre is 2 x 2 tiles of side `tile_size`; ring k (between half-widths
    R(k-1) and R(k)) is a 4 x 4 grid of side R(k-1) minus its middle 2 x 2.
    """
    levels = ring_levels(stand.tile_size, stand.half_size)
    out = [(u0, v0, u1, v1) for u0, u1 in ((-levels[0], 0.0), (0.0, levels[0]))
           for v0, v1 in ((-levels[0], 0.0), (0.0, levels[0]))]  # fmt: skip
    for inner, outer in zip(levels, levels[1:], strict=False):
        lines = [-outer, -inner, 0.0, inner, outer]
        for i in range(4):
            for j in range(4):
                if i in (1, 2) and j in (1, 2):
                    continue
                out.append((lines[i], lines[j], lines[i + 1], lines[j + 1]))
    return out


def plane_mesh(stand: StandIn, plane: Plane) -> tuple[np.ndarray, np.ndarray]:
    """The plane stand-in as float32 (N, 3) vertices and uint32 (M, 3) faces.

    Watertight: tiles share vertex indices, and a tile edge that meets two
    smaller tiles also carries their shared corner (no T-junctions). Faces are
    counter-clockwise about the plane's normal, so the face normal is the
    plane's. A tile is two triangles, or, where one edge carries such a corner,
    a fan of three from it; no vertex is added inside a tile.
    """
    n, _ = _unit_plane(plane)
    helper = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    t1 = np.cross(helper, n)
    t1 /= np.linalg.norm(t1)
    t2 = np.cross(n, t1)
    tiles = plane_tiles(stand)
    index: dict[tuple[float, float], int] = {}
    for u0, v0, u1, v1 in tiles:
        for key in ((u0, v0), (u1, v0), (u1, v1), (u0, v1)):
            index.setdefault(key, len(index))
    corners = set(index)
    faces = []
    for u0, v0, u1, v1 in tiles:
        ring = [(u0, v0), (u1, v0), (u1, v1), (u0, v1)]
        boundary = []
        for a, b in zip(ring, ring[1:] + ring[:1], strict=True):
            boundary.append(a)
            middle = ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)
            if middle in corners:
                boundary.append(middle)
        extra = len(boundary) - 4
        if extra == 1:  # fan from the one corner of the smaller neighbours: no new vertex
            start = next(i for i, key in enumerate(boundary) if key not in ring)
            boundary = boundary[start:] + boundary[:start]
            apex, rest = boundary[0], boundary[1:]
        elif extra == 0:
            apex, rest = ring[0], ring[1:]
        else:  # not made by plane_tiles (neighbours differ by at most one halving)
            apex = ((u0 + u1) / 2, (v0 + v1) / 2)
            index.setdefault(apex, len(index))
            rest = boundary + boundary[:1]
        for a, b in zip(rest, rest[1:], strict=False):
            faces.append((index[apex], index[a], index[b]))
    uv = np.array(list(index), dtype=float)
    centre = np.asarray(stand.centre, dtype=float)
    vertices = centre + uv[:, :1] * t1 + uv[:, 1:] * t2
    return vertices.astype(np.float32), np.array(faces, dtype=np.uint32)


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
    >>> [(s.shape, s.half_size, s.tile_size, s.tiles) for s in stand_ins(scene)]  # doctest: +SKIP
    [('mesh', 4096.0, 1.0, 148)]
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
        # A plane mesh's corner lies sqrt(2) half-sizes from its centre; a
        # cylinder's end cap rim lies a half-size along plus a radius across.
        reach = math.sqrt(2.0) * s.half_size + float(np.linalg.norm(np.asarray(s.centre) - camera))
        obj = scene.objects[s.object_index]
        if isinstance(obj, InfiniteCylinder):
            reach += obj.radius
        far = max(far, reach)
    return far
