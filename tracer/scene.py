"""The scene model: what a scene file says, validated and typed.

Every renderer (this tracer, the Mitsuba reference) reads these plain, frozen
data classes; none of them knows the TOML format. `tracer.loader` builds them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import _core

Vec3 = tuple[float, float, float]

# Primitive kinds, in the order of their codes in the per-pixel masks, as the core
# names them (scene.h kKindNames). The names are the feature words
# (docs/scene-format.md), so a mask names the feature it gates.
PRIMITIVE_KINDS: tuple[str, ...] = tuple(_core.KINDS)
KIND_CODE: dict[str, int] = {name: code for code, name in enumerate(PRIMITIVE_KINDS)}

FALLOFFS: tuple[str, ...] = ("inverse-square", "none")


@dataclass(frozen=True)
class Camera:
    """Pinhole camera; `fov` in degrees across the image width, sizes in pixels."""

    position: Vec3
    look_at: Vec3
    up: Vec3
    fov: float
    width: int
    height: int


@dataclass(frozen=True)
class RenderSettings:
    """How to render: samples per pixel (n x n), surfaces per path, miss radiance."""

    spp: int = 64
    max_depth: int = 4
    background: Vec3 = (0.0, 0.0, 0.0)
    falloff: str = "inverse-square"


@dataclass(frozen=True)
class Material:
    """Diffuse albedo `color`, mirror weight `reflectivity` (k) and its tint."""

    name: str
    color: Vec3
    reflectivity: float = 0.0
    mirror_color: Vec3 = (1.0, 1.0, 1.0)
    two_sided: bool = False


@dataclass(frozen=True)
class PointLight:
    """Radiant intensity is `intensity * color` (W/sr)."""

    position: Vec3
    color: Vec3
    intensity: float


@dataclass(frozen=True)
class Sphere:
    center: Vec3
    radius: float
    material: str
    kind: str = field(default="sphere", init=False)


@dataclass(frozen=True)
class Plane:
    """The points x with normal . x + d = 0; the front side has normal . x + d > 0."""

    normal: Vec3
    d: float
    material: str
    kind: str = field(default="plane", init=False)


@dataclass(frozen=True)
class InfiniteCylinder:
    """Infinite along `axis` ("x", "y" or "z"), through `center`."""

    axis: str
    center: Vec3
    radius: float
    material: str
    kind: str = field(default="cylinder-infinite", init=False)


@dataclass(frozen=True)
class FiniteCylinder:
    """From `p0` to `p1`; open unless `caps`."""

    p0: Vec3
    p1: Vec3
    radius: float
    caps: bool
    material: str
    kind: str = field(default="cylinder-finite", init=False)


@dataclass(frozen=True)
class Triangle:
    """Front face counter-clockwise seen from the front; normal (v2-v1) x (v3-v1)."""

    vertices: tuple[Vec3, Vec3, Vec3]
    material: str
    kind: str = field(default="triangle", init=False)


@dataclass(frozen=True, eq=False)
class Mesh:
    """Triangles from a mesh file: float64 (N, 3) vertices and int32 (M, 3) faces."""

    file: Path
    vertices: np.ndarray
    faces: np.ndarray
    material: str
    dropped: int = 0
    kind: str = field(default="mesh", init=False)


SceneObject = Sphere | Plane | InfiniteCylinder | FiniteCylinder | Triangle | Mesh


@dataclass(frozen=True)
class Gate:
    """Per-scene comparison limits; None means the suite's default."""

    ssim_min: float | None = None
    delta_e_mean_max: float | None = None
    delta_e_p99_max: float | None = None
    bias_max: float | None = None  # largest mean relative bias inside a mask
    flip_max: float | None = None  # largest mean FLIP of the image; None: no FLIP gate
    exposure: float = 1.0
    reason: str | None = None


@dataclass(frozen=True)
class SceneInfo:
    title: str
    features: tuple[str, ...]
    description: str = ""
    version: int = 1


@dataclass(frozen=True, eq=False)
class Scene:
    """A whole, validated scene. `path`, `source` and `parameters` identify it for caches.

    `parameters` are the ``$name`` values a caller gave a Mitsuba XML scene
    (``-D name=value``), sorted; a reference render passes them to Mitsuba again.
    """

    path: Path
    source: bytes
    info: SceneInfo
    camera: Camera
    render: RenderSettings
    materials: dict[str, Material]
    lights: tuple[PointLight, ...]
    objects: tuple[SceneObject, ...]
    gate: Gate = Gate()
    parameters: tuple[tuple[str, str], ...] = ()

    def material_of(self, obj: SceneObject) -> Material:
        return self.materials[obj.material]

    @property
    def mesh_files(self) -> tuple[Path, ...]:
        return tuple(o.file for o in self.objects if isinstance(o, Mesh))

    @property
    def has_reflection(self) -> bool:
        used = {o.material for o in self.objects}
        return any(self.materials[m].reflectivity > 0 for m in used)
