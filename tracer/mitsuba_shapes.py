"""Mitsuba shapes as the model's objects.

| Mitsuba     | object                 | how                                                  |
|-------------|------------------------|------------------------------------------------------|
| `sphere`    | sphere                 | center, radius; to_world a uniform scale and move    |
| `cylinder`  | finite cylinder, open  | p0, p1, radius; to_world a uniform scale, rotation, move |
| `rectangle` | 2 triangles            | [-1, 1]^2 at z = 0 through to_world (exact)          |
| `disk`      | a fan of triangles     | the unit circle at z = 0, inscribed polygon           |
| `ply`/`obj` | mesh                   | filename; to_world as the mesh's `transform`         |

A rectangle or disk faces to_world's image of +z as a normal (Mitsuba
transforms it as a normal), so a mirroring to_world reverses the winding. A
disk's polygon has enough sides that its edge stays within
`DISK_EDGE_PIXELS` of the true circle as the camera sees it; the count and
the error are stated in the scene's description.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from . import mitsuba_plugins as mp
from . import transform
from .mitsuba_xml import Where

# The most a disk's polygon may depart from its circle, in pixels seen from the camera:
# the stand-ins' bound (reference/standins.py), below what a box-filtered edge pixel shows.
DISK_EDGE_PIXELS = 0.25
# Sides of a disk's polygon: at least a visible circle's, at most what keeps a scene of
# many disks within the object limit (each side is one triangle object).
MIN_DISK_SIDES, MAX_DISK_SIDES = 16, 1024
# Relative tolerance for a to_world that must be a rotation times a uniform scale.
SIMILARITY_TOLERANCE = 1e-6


def _similar(m: np.ndarray, at: Where) -> float:
    s = transform.similarity_scale(m, SIMILARITY_TOLERANCE)
    if s is None:
        raise at.fail(
            "to_world shears or scales unevenly: the model has no ellipsoids or elliptic cylinders"
        )
    if np.linalg.det(m[:3, :3]) < 0:
        raise at.fail("to_world mirrors the shape (a negative scale): its normals would turn in")
    return s


def sphere(spec: dict, at: Where) -> dict:
    mp.check_properties(spec, at, ("center", "radius", "to_world", "flip_normals"))
    _no_flip(spec, at)
    m, _ = mp.matrix(spec, at, "to_world")
    s = _similar(m, at)
    center = transform.apply_point(m, mp.vec3(spec, at, "center", (0.0, 0.0, 0.0)))
    radius = s * mp.number(spec, at, "radius", 1.0)
    return {"type": "sphere", "center": center.tolist(), "radius": radius}


def cylinder(spec: dict, at: Where) -> dict:
    mp.check_properties(spec, at, ("p0", "p1", "radius", "to_world", "flip_normals"))
    _no_flip(spec, at)
    m, _ = mp.matrix(spec, at, "to_world")
    s = _similar(m, at)
    p0 = transform.apply_point(m, mp.vec3(spec, at, "p0", (0.0, 0.0, 0.0)))
    p1 = transform.apply_point(m, mp.vec3(spec, at, "p1", (0.0, 0.0, 1.0)))
    radius = s * mp.number(spec, at, "radius", 1.0)
    return {
        "type": "cylinder",
        "p0": p0.tolist(),
        "p1": p1.tolist(),
        "radius": radius,
        "caps": False,
    }


def _no_flip(spec: dict, at: Where) -> None:
    if mp.boolean(spec, at, "flip_normals", False):
        raise at.fail("flip_normals: the model's normals point outward (or follow the winding)")


def _triangles(points: np.ndarray, fan: list[tuple[int, int, int]], m: np.ndarray) -> list[dict]:
    world = transform.apply_points(m, points)
    flip = np.linalg.det(m[:3, :3]) < 0
    return [
        {
            "type": "triangle",
            "vertices": [world[i].tolist() for i in ((a, c, b) if flip else (a, b, c))],
        }
        for a, b, c in fan
    ]


def rectangle(spec: dict, at: Where) -> list[dict]:
    mp.check_properties(spec, at, ("to_world", "flip_normals"))
    _no_flip(spec, at)
    m, _ = mp.matrix(spec, at, "to_world")
    corners = np.array([[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [1.0, 1.0, 0.0], [-1.0, 1.0, 0.0]])
    return _triangles(corners, [(0, 1, 2), (0, 2, 3)], m)


def _pixel_angle(camera: dict) -> float:
    """The smallest angle one pixel spans anywhere in the image (at its corners)."""
    half = math.tan(math.radians(camera["fov"]) / 2.0)
    pitch = 2.0 * half / camera["width"]
    corner = math.hypot(half, half * camera["height"] / camera["width"])
    return pitch / (1.0 + corner * corner)


def disk_sides(m: np.ndarray, camera: dict) -> tuple[int, float]:
    """Sides of the polygon for disk `m` seen by `camera`, and its edge error in pixels."""
    radius = float(np.linalg.svd(m[:3, :2], compute_uv=False)[0])
    distance = float(np.linalg.norm(m[:3, 3] - np.asarray(camera["position"]))) - radius
    per_pixel = _pixel_angle(camera) * max(distance, 1e-12)  # world size of a pixel there

    def error(sides: int) -> float:
        return radius * (1.0 - math.cos(math.pi / sides)) / per_pixel

    sides = MIN_DISK_SIDES
    while sides < MAX_DISK_SIDES and error(sides) > DISK_EDGE_PIXELS:
        sides *= 2
    return sides, error(sides)


def disk(spec: dict, at: Where, camera: dict) -> tuple[list[dict], int, float]:
    """The disk's triangles, their count and the edge error in pixels."""
    mp.check_properties(spec, at, ("to_world", "flip_normals"))
    _no_flip(spec, at)
    m, _ = mp.matrix(spec, at, "to_world")
    if abs(np.linalg.det(m[:3, :3])) < 1e-300:
        raise at.fail("to_world flattens the disk to a line")
    sides, error = disk_sides(m, camera)
    angles = 2.0 * math.pi * np.arange(sides) / sides
    rim = np.stack([np.cos(angles), np.sin(angles), np.zeros(sides)], axis=1)
    points = np.concatenate([[[0.0, 0.0, 0.0]], rim])
    fan = [(0, 1 + i, 1 + (i + 1) % sides) for i in range(sides)]
    return _triangles(points, fan, m), sides, error


def mesh(spec: dict, at: Where, scene_folder: Path) -> tuple[dict, bool]:
    """The mesh object, and whether Mitsuba would shade it with vertex normals."""
    mp.check_properties(
        spec, at, ("filename", "to_world", "face_normals", "flip_normals", "flip_tex_coords")
    )
    _no_flip(spec, at)
    name = mp.string(spec, at, "filename", "")
    if not name:
        raise at.fail("missing 'filename'")
    if Path(name).suffix.lower() != f".{spec['type']}":
        raise at.fail(f"expected a .{spec['type']} file, got '{name}'")
    written_in = at.file.parent if at.key.startswith("line ") else scene_folder
    relative = os.path.relpath(os.path.abspath(written_in / name), os.path.abspath(scene_folder))
    m, _ = mp.matrix(spec, at, "to_world")
    out: dict = {"type": "mesh", "file": relative}
    if not np.array_equal(m, np.eye(4)):
        out["transform"] = m.tolist()
    return out, not mp.boolean(spec, at, "face_normals", False)
