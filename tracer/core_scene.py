"""Packs a `Scene` into the flat, per-kind arrays the C++ core reads."""

from __future__ import annotations

from collections.abc import Collection, Iterable

import numpy as np

from . import _core
from .faults import core_faults
from .numerics import numerics_flags
from .plan import make_plan
from .scene import (
    KIND_CODE,
    FiniteCylinder,
    InfiniteCylinder,
    Mesh,
    Plane,
    Scene,
    Sphere,
    Triangle,
)

_AXES = {"x": 0, "y": 1, "z": 2}


# How the core picks a primitive's intersection test: by kind in flat arrays (the
# renderer), or through virtual calls on Shape objects (only to measure the cost).
DISPATCHES = ("kind", "virtual")
# How the core traces camera rays: the integrator's lanes (the renderer), or each
# ray alone through trace_path, the model's statement (trace_path.h), with no
# grids and no specialisation: the specification the lanes must match byte for byte.
INTEGRATORS = ("lanes", "path")


def _rows(rows: list[list[float]], cols: int) -> np.ndarray:
    return np.ascontiguousarray(np.asarray(rows, dtype=np.float64).reshape(-1, cols))


def _info(rows: list[list[int]], cols: int) -> np.ndarray:
    return np.ascontiguousarray(np.asarray(rows, dtype=np.int32).reshape(-1, cols))


def build_core_scene(
    scene: Scene,
    spp: int | None = None,
    seed: int = 0,
    faults: Iterable[str] = (),
    numerics: str = "robust",
    adaptive: bool = False,
    specialise: bool | Collection[str] = True,
    dispatch: str = "kind",
    integrator: str = "lanes",
) -> _core.Scene:
    """The core's copy of `scene`, rendered at `spp` (default: the scene's) with `seed`.

    `numerics` (see `tracer.numerics.NUMERICS`) picks the robust algorithms or one
    of the textbook ones the hard-case suite compares them with; `adaptive` takes
    the full spp only where a pilot at pixel corners and centres finds an edge (render.h);
    `specialise` lets `tracer.plan` drop work the scene cannot need; `dispatch`
    "virtual" intersects through virtual calls instead of by kind (shape.h), to
    measure the difference; `integrator` "path" traces each camera ray alone through
    the model's statement (`INTEGRATORS`), with every specialisation off.
    """
    if dispatch not in DISPATCHES:
        raise ValueError(f"dispatch must be one of {', '.join(DISPATCHES)}, got {dispatch!r}")
    if dispatch == "virtual" and (numerics != "robust" or tuple(faults)):
        raise ValueError("dispatch 'virtual' supports the robust numerics without faults only")
    if integrator not in INTEGRATORS:
        raise ValueError(f"integrator must be one of {', '.join(INTEGRATORS)}, got {integrator!r}")
    if integrator == "path" and (adaptive or tuple(faults)):
        raise ValueError("integrator 'path' renders without adaptive sampling and faults only")
    if integrator == "path":
        specialise = False
    tutorial, offset = numerics_flags(numerics)
    mat_index = {name: i for i, name in enumerate(scene.materials)}
    prims: dict[type, list] = {k: [] for k in (Sphere, Plane, InfiniteCylinder, FiniteCylinder)}
    info: dict[type, list] = {k: [] for k in (Sphere, Plane, InfiniteCylinder, FiniteCylinder)}
    vertices: list[np.ndarray] = []
    triangles: list[np.ndarray] = []
    groups: list[list[int]] = []
    vertex_count = 0
    for obj_index, obj in enumerate(scene.objects):
        m = mat_index[obj.material]
        if isinstance(obj, Triangle | Mesh):
            v, f = (
                (np.asarray(obj.vertices, np.float64), np.array([[0, 1, 2]], np.int32))
                if isinstance(obj, Triangle)
                else (obj.vertices, obj.faces)
            )
            group = np.full((len(f), 1), len(groups), np.int32)
            triangles.append(np.hstack([f.astype(np.int32) + vertex_count, group]))
            vertices.append(v)
            vertex_count += len(v)
            groups.append([m, obj_index, KIND_CODE[obj.kind]])
            continue
        if isinstance(obj, Sphere):
            row = [*obj.center, obj.radius]
        elif isinstance(obj, Plane):
            row = [*obj.normal, obj.d]
        elif isinstance(obj, InfiniteCylinder):
            row = [*obj.center, obj.radius, _AXES[obj.axis]]
        else:
            assert isinstance(obj, FiniteCylinder)
            row = [*obj.p0, *obj.p1, obj.radius, float(obj.caps)]
        prims[type(obj)].append(row)
        info[type(obj)].append([m, obj_index])
    materials = [
        [*mt.color, mt.reflectivity, *mt.mirror_color, mt.two_sided]
        for mt in scene.materials.values()
    ]
    lights = [[*li.position, *(li.intensity * c for c in li.color)] for li in scene.lights]
    cam = scene.camera
    settings = scene.render
    plan = make_plan(scene, specialise, numerics)
    return _core.make_scene(
        _rows(prims[Sphere], 4),
        _info(info[Sphere], 2),
        _rows(prims[Plane], 4),
        _info(info[Plane], 2),
        _rows(prims[InfiniteCylinder], 5),
        _info(info[InfiniteCylinder], 2),
        _rows(prims[FiniteCylinder], 8),
        _info(info[FiniteCylinder], 2),
        np.ascontiguousarray(np.concatenate(vertices) if vertices else np.zeros((0, 3))),
        np.ascontiguousarray(
            np.concatenate(triangles) if triangles else np.zeros((0, 4), np.int32)
        ),
        _info(groups, 3),
        tutorial,
        offset,
        _rows(materials, 8),
        _rows(lights, 6),
        _rows([[*cam.position, *cam.look_at, *cam.up, cam.fov, cam.width, cam.height]], 12),
        _rows(
            [
                [
                    spp or settings.spp,
                    settings.max_depth,
                    *settings.background,
                    settings.falloff == "inverse-square",
                    seed,
                    adaptive,
                    plan.shadow_rays,
                    dispatch == "virtual",
                    plan.mesh_behind_facets,
                    plan.direction_grids,
                    integrator == "path",
                    plan.primitive_bvh_min,
                ]
            ],
            14,
        ),
        core_faults(faults),
    )
