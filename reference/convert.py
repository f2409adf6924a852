"""The scene model as a Mitsuba 3 scene dictionary (docs/mitsuba-xml.md maps the other way).

| scene            | Mitsuba                                                          |
|------------------|------------------------------------------------------------------|
| camera           | `perspective`, `fov_axis="x"`, `look_at`; `hdrfilm`, box filter    |
| sphere           | `sphere` (center, radius)                                        |
| finite cylinder  | `cylinder` (p0, p1, radius) + a `disk` per cap, normals outward   |
| triangles        | one in-memory `Mesh` per material, no vertex normals (face normals)|
| mesh             | an in-memory `Mesh` from its arrays, no vertex normals           |
| plane            | tiled in-memory `Mesh` stand-in (see `reference.standins`)       |
| infinite cylinder| `cylinder` stand-in (see `reference.standins`)                   |
| material         | `diffuse` (k=0), `conductor` "none" (k=1), else `blendbsdf`(k)    |
| light            | `point`, intensity = intensity * color                           |

Shape ids encode nothing; `shape_kinds` maps each id to its primitive kind code,
and the integrator reads that map. There is no `constant` emitter: the
background is the integrator's miss radiance.

Load the dictionary with `load_scene_dict` (``mi.load_dict(..., optimize=False)``):
Mitsuba's default optimisation merges every mesh that shares a BSDF into one
shape with an empty id (two planes of one material, or a plane and a triangle),
which loses the shape-to-kind map. The scene asks Embree for robust
(watertight) intersections, so no ray slips through a shared mesh edge.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import mitsuba as mi
import numpy as np

from reference.standins import StandIn, axis_vector, farthest_distance, plane_mesh, stand_ins
from reference.variant import choose_variant
from tracer.scene import (
    KIND_CODE,
    FiniteCylinder,
    InfiniteCylinder,
    Material,
    Mesh,
    Plane,
    Scene,
    Sphere,
    Triangle,
)

WHITTED_INTEGRATOR = "whitted_ref"
SAMPLERS = ("stratified", "independent", "multijitter")
# Near clip: the model has no near clipping; Mitsuba needs a positive one, and
# nothing in a scene sits within 1e-4 units of the camera.
NEAR_CLIP = 1.0e-4
# Far clip: the model clips nothing within 1e6 units (docs/scene-format.md); and twice the
# farthest stand-in corner, so a stand-in is never cut by the camera.
FAR_CLIP_MIN = 1.0e6
FAR_CLIP_MARGIN = 2.0


@dataclass(frozen=True)
class MeshData:
    """Triangles bound for one Mitsuba mesh: float32 (N, 3) vertices, uint32 (M, 3) faces."""

    shape_id: str
    kind: str
    vertices: np.ndarray
    faces: np.ndarray
    material: Material


MeshBuilder = Callable[[MeshData, dict], object]


def _rgb(value) -> dict:
    return {"type": "rgb", "value": [float(v) for v in value]}


def material_dict(mat: Material) -> dict:
    """The BSDF of a material: diffuse, mirror, their blend by k; two-sided if asked."""
    diffuse = {"type": "diffuse", "reflectance": _rgb(mat.color)}
    mirror = {
        "type": "conductor",
        "material": "none",
        "specular_reflectance": _rgb(mat.mirror_color),
    }
    k = float(mat.reflectivity)
    if k == 0.0:
        bsdf = diffuse
    elif k == 1.0:
        bsdf = mirror
    else:
        # blendbsdf's weight selects the second BSDF: weight k gives the mirror k.
        bsdf = {"type": "blendbsdf", "weight": k, "bsdf_0": diffuse, "bsdf_1": mirror}
    return {"type": "twosided", "bsdf": bsdf} if mat.two_sided else bsdf


def frame_matrix(centre, normal, scale_xy: float) -> np.ndarray:
    """4x4 to_world taking a unit shape in z=0 (normal +z) to `centre`, facing `normal`.

    The frame is right-handed, so Mitsuba's normal is exactly `normal`.
    """
    n = np.asarray(normal, dtype=float)
    n = n / np.linalg.norm(n)
    helper = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    t1 = np.cross(helper, n)
    t1 /= np.linalg.norm(t1)
    t2 = np.cross(n, t1)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = t1 * scale_xy, t2 * scale_xy, n, centre
    return m


def _transform(matrix: np.ndarray) -> mi.ScalarTransform4f:
    return mi.ScalarTransform4f(matrix.tolist())


def _finite_cylinder(obj: FiniteCylinder, bsdf: dict, sid: str) -> dict[str, dict]:
    out = {sid: {"type": "cylinder", "p0": list(obj.p0), "p1": list(obj.p1),
                 "radius": obj.radius, "bsdf": bsdf}}  # fmt: skip
    if obj.caps:
        axis = np.asarray(obj.p1, dtype=float) - np.asarray(obj.p0, dtype=float)
        for name, centre, normal in (("cap0", obj.p0, -axis), ("cap1", obj.p1, axis)):
            matrix = frame_matrix(np.asarray(centre, dtype=float), normal, obj.radius)
            out[f"{sid}_{name}"] = {"type": "disk", "to_world": _transform(matrix), "bsdf": bsdf}
    return out


def _infinite_cylinder(stand: StandIn, obj: InfiniteCylinder, bsdf: dict) -> dict:
    half = stand.half_size * axis_vector(obj.axis)
    centre = np.asarray(stand.centre)
    return {"type": "cylinder", "p0": (centre - half).tolist(), "p1": (centre + half).tolist(),
            "radius": obj.radius, "bsdf": bsdf}  # fmt: skip


def shape_id(index: int, kind: str) -> str:
    """Mitsuba id of scene object `index` (caps add `_cap0` / `_cap1`)."""
    return f"obj{index:03d}_{kind}"


def mesh_data(scene: Scene) -> list[MeshData]:
    """Mitsuba-ready arrays: triangles grouped per material, each mesh, each plane stand-in."""
    out = []
    groups: dict[str, list[np.ndarray]] = {}
    for obj in scene.objects:
        if isinstance(obj, Triangle):
            groups.setdefault(obj.material, []).append(np.asarray(obj.vertices, dtype=float))
    for g, (name, tris) in enumerate(groups.items()):
        vertices = np.concatenate(tris).astype(np.float32)
        faces = np.arange(len(vertices), dtype=np.uint32).reshape(-1, 3)
        out.append(
            MeshData(f"triangles{g:03d}", "triangle", vertices, faces, scene.materials[name])
        )
    for index, obj in enumerate(scene.objects):
        if isinstance(obj, Mesh) and len(obj.faces):
            out.append(
                MeshData(
                    shape_id(index, obj.kind),
                    obj.kind,
                    np.asarray(obj.vertices, dtype=np.float32),
                    np.asarray(obj.faces, dtype=np.uint32),
                    scene.material_of(obj),
                )
            )
    for stand in stand_ins(scene):
        obj = scene.objects[stand.object_index]
        if isinstance(obj, Plane):
            vertices, faces = plane_mesh(stand, obj)
            sid = shape_id(stand.object_index, obj.kind)
            out.append(MeshData(sid, obj.kind, vertices, faces, scene.material_of(obj)))
    return out


def in_memory_mesh(data: MeshData, bsdf: dict) -> mi.Mesh:
    """A Mitsuba mesh built from arrays, without vertex normals (face normals)."""
    props = mi.Properties()
    props["bsdf"] = mi.load_dict(bsdf)
    mesh = mi.Mesh(data.shape_id, len(data.vertices), len(data.faces), props, False, False)
    params = mi.traverse(mesh)
    # The buffers' own types: JIT arrays, or dynamic arrays in scalar variants.
    params["vertex_positions"] = type(params["vertex_positions"])(data.vertices.ravel())
    params["faces"] = type(params["faces"])(data.faces.ravel())
    params.update()
    return mesh


def shapes_dict(scene: Scene, mesh_builder: MeshBuilder = in_memory_mesh) -> dict:
    """Every Mitsuba shape of `scene`, keyed by shape id."""
    stands = {s.object_index: s for s in stand_ins(scene)}
    out: dict = {}
    for index, obj in enumerate(scene.objects):
        bsdf = material_dict(scene.material_of(obj))
        sid = shape_id(index, obj.kind)
        if isinstance(obj, Sphere):
            out[sid] = {"type": "sphere", "center": list(obj.center), "radius": obj.radius,
                        "bsdf": bsdf}  # fmt: skip
        elif isinstance(obj, FiniteCylinder):
            out.update(_finite_cylinder(obj, bsdf, sid))
        elif isinstance(obj, InfiniteCylinder):
            out[sid] = _infinite_cylinder(stands[index], obj, bsdf)
    for data in mesh_data(scene):
        out[data.shape_id] = mesh_builder(data, material_dict(data.material))
    return out


def shape_kinds(scene: Scene) -> dict[str, int]:
    """Map each Mitsuba shape id of `scene` to `KIND_CODE` of the object it stands for.

    Examples
    --------
    >>> shape_kinds(scene)  # doctest: +SKIP
    {'obj000_sphere': 0, 'obj001_plane': 1}
    """
    out: dict[str, int] = {}
    for index, obj in enumerate(scene.objects):
        if isinstance(obj, Triangle | Mesh | Plane):
            continue  # in mesh_data
        sid = shape_id(index, obj.kind)
        out[sid] = KIND_CODE[obj.kind]
        if isinstance(obj, FiniteCylinder) and obj.caps:
            out[f"{sid}_cap0"] = out[f"{sid}_cap1"] = KIND_CODE[obj.kind]
    for data in mesh_data(scene):
        out[data.shape_id] = KIND_CODE[data.kind]
    return out


def light_id(index: int) -> str:
    """Mitsuba id of light `index`; the integrator orders lights by it."""
    return f"light{index:03d}"


def lights_dict(scene: Scene) -> dict:
    """One `point` emitter per light, radiant intensity intensity * color."""
    return {
        light_id(i): {
            "type": "point",
            "position": list(light.position),
            "intensity": _rgb(np.asarray(light.color) * light.intensity),
        }
        for i, light in enumerate(scene.lights)
    }


def look_at_matrix(scene: Scene) -> np.ndarray:
    """The camera's to_world, exactly Mitsuba's `look_at`."""
    cam = scene.camera
    t = mi.ScalarTransform4f().look_at(origin=cam.position, target=cam.look_at, up=cam.up)
    return np.array(t.matrix, dtype=float)


def sensor_dict(scene: Scene, spp: int, seed: int = 0, sampler: str = "stratified") -> dict:
    """The perspective camera with its box-filtered RGB film and sampler."""
    if sampler not in SAMPLERS:
        raise ValueError(f"sampler must be one of {SAMPLERS}, not {sampler!r}")
    cam = scene.camera
    return {
        "type": "perspective",
        "fov": float(cam.fov),
        "fov_axis": "x",
        "near_clip": NEAR_CLIP,
        "far_clip": max(FAR_CLIP_MIN, FAR_CLIP_MARGIN * farthest_distance(scene)),
        "to_world": _transform(look_at_matrix(scene)),
        "film": {
            "type": "hdrfilm",
            "width": int(cam.width),
            "height": int(cam.height),
            "rfilter": {"type": "box"},
            "pixel_format": "rgb",
        },
        "sampler": {"type": sampler, "sample_count": int(spp), "seed": int(seed)},
    }


def whitted_dict(scene: Scene) -> dict:
    """Parameters of the Whitted integrator for `scene` (see `reference.integrator`)."""
    return {
        "type": WHITTED_INTEGRATOR,
        "max_depth": int(scene.render.max_depth),
        "falloff": scene.render.falloff,
        "background": ",".join(repr(float(v)) for v in scene.render.background),
        "shape_kinds": ",".join(f"{k}={v}" for k, v in shape_kinds(scene).items()),
        "light_count": len(scene.lights),
    }


def scene_to_dict(
    scene: Scene,
    spp: int,
    seed: int = 0,
    sampler: str = "stratified",
    integrator: dict | None = None,
    mesh_builder: MeshBuilder = in_memory_mesh,
) -> dict:
    """The whole scene as a dictionary for `mi.load_dict`.

    Meshes are built in memory, so this needs a Mitsuba variant: the current
    one, or `reference.choose_variant()`'s when none is set. The Whitted
    integrator must be registered (`reference.integrator.register`) before
    loading unless `integrator` names another one.

    Parameters
    ----------
    scene
        The validated scene model.
    spp
        Samples per pixel (a perfect square for `stratified`).
    seed
        Sampler seed.
    sampler
        `stratified`, `independent` or `multijitter`.
    integrator
        An integrator dictionary to use instead of the Whitted one (e.g. the
        stock `{"type": "path", "max_depth": 2}`).
    mesh_builder
        How a triangle group becomes a shape entry (in memory by default).

    Examples
    --------
    >>> mi_scene = load_scene_dict(scene_to_dict(scene, spp=16))  # doctest: +SKIP
    """
    if mi.variant() is None:
        choose_variant()
    out = {"type": "scene", "integrator": integrator or whitted_dict(scene)}
    out["embree_use_robust_intersections"] = True
    out["sensor"] = sensor_dict(scene, spp, seed, sampler)
    out.update(lights_dict(scene))
    out.update(shapes_dict(scene, mesh_builder))
    return out


def load_scene_dict(spec: dict):
    """`mi.load_dict` without the optimisation that merges meshes sharing a BSDF.

    A merged shape has an empty id and may mix primitive kinds (a plane and a
    triangle of one material), so the Whitted integrator could not name the
    kind of a hit.
    """
    return mi.load_dict(spec, optimize=False)
