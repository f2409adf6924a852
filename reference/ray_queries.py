"""Ray queries in Mitsuba: nearest hits, shadow tests and mirror bounces of given rays.

The hard cases (`harness.hardcases`) ask Mitsuba these through `MitsubaScene`.
Shapes are plain Mitsuba shapes built here with `mi.load_dict` (not
`scene_to_dict`'s camera-sized stand-ins), so each hard case controls the
exact geometry: a `sphere`, a `cylinder` (+ `disk` caps), the suite's tiled
mesh stand-in for a plane, and an in-memory mesh for triangles. Infinite primitives get a stand-in
of half-size `standin_size`, chosen by each case so that no ray of the case can
reach the edge. As in `reference.convert`, Embree is asked for robust
(watertight) triangle tests and the scene is not optimised (shapes keep ids).
Rays are float32 (the `llvm_ad_rgb` variant); spawned rays use Mitsuba's own
`spawn_ray` / `spawn_ray_to`, so its RayEpsilon and ShadowEpsilon apply.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import drjit as dr
import mitsuba as mi
import numpy as np

from reference.convert import MeshData, frame_matrix, in_memory_mesh
from reference.standins import StandIn, plane_mesh, ring_levels
from reference.variant import choose_variant
from tracer.scene import (
    FiniteCylinder,
    InfiniteCylinder,
    Material,
    Mesh,
    Plane,
    SceneObject,
    Sphere,
)

_AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}


def _diffuse() -> dict:
    return {"type": "diffuse"}


def _mesh(index: int, vertices: np.ndarray, faces: np.ndarray) -> mi.Mesh:
    data = MeshData(
        f"s{index:03d}",
        "mesh",
        np.asarray(vertices, dtype=np.float32),
        np.asarray(faces, dtype=np.uint32),
        Material("matte", (0.5, 0.5, 0.5)),
    )
    return in_memory_mesh(data, _diffuse())


def _transform(matrix: np.ndarray) -> mi.ScalarTransform4f:
    return mi.ScalarTransform4f(np.asarray(matrix, dtype=float).tolist())


def _plane(index: int, plane: Plane, size: float):
    """The suite's own plane stand-in (`reference.standins.plane_mesh`): tiles doubling
    from unit squares at the plane's point nearest the origin out to `size`.

    A single `rectangle` that large errs by ~size * 2^-24 in t (1e-3 relative at
    1e4), which would measure the stand-in rather than Mitsuba's intersection.
    """
    n = np.asarray(plane.normal, dtype=float)
    length = float(np.linalg.norm(n))
    centre = tuple((-(plane.d / length) * (n / length)).tolist())
    half = 2.0 ** math.ceil(math.log2(size))
    tile = 2.0 ** math.ceil(math.log2(max(1.0, abs(plane.d / length))))
    rings = len(ring_levels(tile, half)) - 1
    stand = StandIn(
        index, plane.kind, "mesh", centre, half, 0.0, False, tile, rings, 4 + 12 * rings
    )
    vertices, faces = plane_mesh(stand, plane)
    return _mesh(index, vertices, faces)


def _finite_cylinder(sid: str, cyl: FiniteCylinder) -> dict[str, dict]:
    out = {
        sid: {
            "type": "cylinder",
            "p0": list(cyl.p0),
            "p1": list(cyl.p1),
            "radius": cyl.radius,
            "bsdf": _diffuse(),
        }
    }
    if cyl.caps:
        axis = np.subtract(cyl.p1, cyl.p0)
        for name, centre, normal in (("c0", cyl.p0, -axis), ("c1", cyl.p1, axis)):
            matrix = frame_matrix(np.asarray(centre, dtype=float), normal, cyl.radius)
            out[f"{sid}{name}"] = {
                "type": "disk",
                "to_world": _transform(matrix),
                "bsdf": _diffuse(),
            }
    return out


def _shape_entries(index: int, obj: SceneObject, size: float) -> dict:
    sid = f"s{index:03d}"
    if isinstance(obj, Sphere):
        return {
            sid: {
                "type": "sphere",
                "center": list(obj.center),
                "radius": obj.radius,
                "bsdf": _diffuse(),
            }
        }
    if isinstance(obj, Plane):
        return {sid: _plane(index, obj, size)}
    if isinstance(obj, InfiniteCylinder):
        c, a = np.asarray(obj.center, dtype=float), np.asarray(_AXES[obj.axis])
        c = c - (c @ a) * a
        return {
            sid: {
                "type": "cylinder",
                "p0": (c - size * a).tolist(),
                "p1": (c + size * a).tolist(),
                "radius": obj.radius,
                "bsdf": _diffuse(),
            }
        }
    if isinstance(obj, FiniteCylinder):
        return _finite_cylinder(sid, obj)
    if isinstance(obj, Mesh):
        return {sid: _mesh(index, obj.vertices, obj.faces)}
    return {sid: _mesh(index, np.asarray(obj.vertices, dtype=float), np.array([[0, 1, 2]]))}


class MitsubaScene:
    """A Mitsuba scene of tracer objects, and the map from its shapes to object indices."""

    def __init__(self, objects: Sequence[SceneObject], standin_size: float = 1e4) -> None:
        choose_variant()
        spec: dict = {"type": "scene", "embree_use_robust_intersections": True}
        for index, obj in enumerate(objects):
            spec.update(_shape_entries(index, obj, standin_size))
        # A tiny cylinder far from the origin gets a float32 to_world that
        # Mitsuba warns is sheared; the figures measure what it then does.
        level = mi.log_level()
        mi.set_log_level(mi.LogLevel.Error)
        try:
            self.scene = mi.load_dict(spec, optimize=False)
        finally:
            mi.set_log_level(level)
        # Each shape's registry id (what si.shape reinterprets to) -> object index.
        self._object_of = {
            int(dr.reinterpret_array(mi.UInt32, mi.ShapePtr(s))[0]): int(s.id()[1:4])
            for s in self.scene.shapes()
        }

    def _rays(self, o: np.ndarray, d: np.ndarray):
        o32 = np.ascontiguousarray(np.asarray(o, dtype=np.float32).T)
        d32 = np.ascontiguousarray(np.asarray(d, dtype=np.float32).T)
        return mi.Ray3f(mi.Point3f(o32), mi.Vector3f(d32))

    def intersect(self, o: np.ndarray, d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Nearest hits: t (float64, inf on a miss) and object index (-1 on a miss)."""
        si = self.scene.ray_intersect(self._rays(o, d))
        valid = np.array(si.is_valid(), dtype=bool)
        t = np.where(valid, np.array(si.t, dtype=np.float64), np.inf)
        ids = np.array(dr.reinterpret_array(mi.UInt32, si.shape), dtype=np.int64)
        prim = np.array([self._object_of.get(int(i), -1) for i in ids], dtype=np.int64)
        return t, np.where(valid, prim, -1)

    def shadow(self, o: np.ndarray, d: np.ndarray, lights: np.ndarray) -> np.ndarray:
        """From each ray's nearest hit, -1 miss / 0 light visible / 1 occluded."""
        si = self.scene.ray_intersect(self._rays(o, d))
        valid = si.is_valid()
        l32 = np.ascontiguousarray(np.asarray(lights, dtype=np.float32).T)
        blocked = self.scene.ray_test(si.spawn_ray_to(mi.Point3f(l32)), valid)
        out = np.array(blocked, dtype=np.int32)
        return np.where(np.array(valid, dtype=bool), out, -1)

    def bounce(self, o: np.ndarray, d: np.ndarray, max_bounces: int) -> np.ndarray:
        """Successive mirror reflections (about the geometric normal) before escaping."""
        ray = self._rays(o, d)
        active = mi.Bool(True)
        count = mi.UInt32(0)
        for _ in range(max_bounces):
            si = self.scene.ray_intersect(ray, active)
            active &= si.is_valid()
            count[active] += 1
            r = ray.d - 2.0 * dr.dot(ray.d, si.n) * si.n
            ray = si.spawn_ray(r)
            dr.eval(ray, active, count)
        return np.array(count, dtype=np.int32)
