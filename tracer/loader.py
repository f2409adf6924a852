"""Load and validate a TOML scene (format version 1, docs/scene-format.md) into a `Scene`.

Validation comes before anything renders: each mistake raises `SceneError`
naming the file, the key path (``objects[2].radius``) and what was expected.
Unknown keys are errors, with a did-you-mean where a known key is close.

Before TOML is parsed, the file must be a regular file of at most
MAX_SCENE_BYTES (read at most that plus one byte), UTF-8 (a leading byte-order
mark is skipped), and within the bounds of `tracer.toml_bounds`: lines of
MAX_TOML_LINE_CHARS, MAX_TOML_NESTING levels of arrays and inline tables,
MAX_TOML_KEY_PARTS dotted parts a key, MAX_TOML_KEYS keys (all in tracer.limits).
Every position and length (points, radii, a plane's distance d / |normal|) lies
within MAX_COORDINATE; mesh files are read once each however many objects name
them, and the scene's meshes together stay within MAX_VERTICES and MAX_TRIANGLES,
checked from PLY headers and while an OBJ streams, before the data is held.

| section       | key          | type             | default            |
|---------------|--------------|------------------|--------------------|
| [scene]       | title        | string           | required           |
|               | features     | list of words    | required           |
|               | description  | string           | ""                 |
|               | version      | the integer 1    | 1                  |
| [camera]      | position     | 3 numbers        | required           |
|               | look_at      | 3 numbers        | required           |
|               | up           | 3 numbers, length >= 1e-100 | [0, 1, 0] |
|               | fov          | degrees in [1e-3, 180) | required     |
|               | width/height | pixels           | required           |
| [render]      | spp          | perfect square   | 64                 |
|               | max_depth    | >= 1             | 4                  |
|               | background   | 3 numbers >= 0   | [0, 0, 0]          |
|               | falloff      | inverse-square/none | inverse-square  |
| [materials.X] | color        | 3 numbers in [0, 1] | required        |
|               | reflectivity | [0, 1]           | 0                  |
|               | mirror_color | 3 numbers in [0, 1] | [1, 1, 1]       |
|               | two_sided    | bool             | false              |
| [[lights]]    | type         | "point"          | "point"            |
|               | position     | 3 numbers        | required           |
|               | color        | 3 numbers >= 0   | [1, 1, 1]          |
|               | intensity    | number >= 0      | required           |
| [[objects]]   | see `_OBJECT_KEYS`; every object names a `material` |    |
|               | plane d      | abs(d) / abs(normal) <= 1e9 |         |
|               | mesh file    | .obj/.ply in the scene's folder |     |
|               | mesh transform | 4 rows of 4 numbers, affine, invertible | none |
| [gate]        | ssim_min, delta_e_mean_max, delta_e_p99_max, bias_max, exposure, reason | |
|               | flip_max     | [0, 1]; a gate only where given, no reason needed | none |
"""

from __future__ import annotations

import difflib
import json
import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from . import limits
from .errors import SceneError
from .mesh_io import MESH_SUFFIXES, MeshData, MeshError, read_mesh
from .regular_file import InputFileError, check_regular, read_bounded
from .scene import (
    FALLOFFS,
    Camera,
    FiniteCylinder,
    Gate,
    InfiniteCylinder,
    Material,
    Mesh,
    Plane,
    PointLight,
    RenderSettings,
    Scene,
    SceneInfo,
    SceneObject,
    Sphere,
    Triangle,
)
from .toml_bounds import parse_bounded_toml

FEATURES: tuple[str, ...] = (
    "sphere",
    "plane",
    "cylinder-infinite",
    "cylinder-finite",
    "triangle",
    "mesh",
    "two-sided",
    "point-light",
    "multi-light",
    "coloured-light",
    "shadow",
    "falloff-none",
    "reflection",
    "blend",
    "interreflection",
    "camera",
    "precision",
)

_SECTIONS = ("scene", "camera", "render", "materials", "lights", "objects", "gate")
_SCENE_KEYS = ("version", "title", "features", "description")
_CAMERA_KEYS = ("position", "look_at", "up", "fov", "width", "height")
_RENDER_KEYS = ("spp", "max_depth", "background", "falloff")
_MATERIAL_KEYS = ("color", "reflectivity", "mirror_color", "two_sided")
_LIGHT_KEYS = ("type", "position", "color", "intensity")
_GATE_KEYS = (
    "ssim_min",
    "delta_e_mean_max",
    "delta_e_p99_max",
    "bias_max",
    "flip_max",
    "exposure",
    "reason",
)
_OBJECT_KEYS = {
    "sphere": ("type", "center", "radius", "material"),
    "plane": ("type", "normal", "d", "material"),
    "cylinder": ("type", "axis", "center", "p0", "p1", "radius", "caps", "material"),
    "triangle": ("type", "vertices", "material"),
    "mesh": ("type", "file", "transform", "material"),
}
# Collinearity test for explicit triangles: twice the area against the squared
# longest edge; below this the triangle has no usable normal in double precision.
_DEGENERATE_TRIANGLE_RATIO = 1e-12
# A mesh transform whose linear part has a smaller determinant flattens the mesh: every
# triangle would be degenerate in double precision.
_SINGULAR_TRANSFORM = 1e-300


@dataclass
class _Meshes:
    """One load's mesh files, each read once (keyed by device and inode), and the
    vertices and triangles its mesh objects add up to (a file named twice counts twice)."""

    read: dict[tuple[int, int], MeshData] = field(default_factory=dict)
    vertices: int = 0
    triangles: int = 0


class _Ctx:
    """Where in which file a value sits, to name it in an error; and the load's options."""

    def __init__(
        self,
        file: Path,
        key: str = "",
        allow_outside: bool = False,
        meshes: _Meshes | None = None,
    ) -> None:
        self.file = file
        self.key = key
        self.allow_outside = allow_outside
        self.meshes = meshes if meshes is not None else _Meshes()

    def sub(self, name: str | int) -> _Ctx:
        key = (
            f"{self.key}[{name}]"
            if isinstance(name, int)
            else (f"{self.key}.{name}" if self.key else name)
        )
        return _Ctx(self.file, key, self.allow_outside, self.meshes)

    def fail(self, message: str) -> SceneError:
        return SceneError(self.file, self.key, message)


# ---- typed readers ----------------------------------------------------------


def _check_keys(ctx: _Ctx, table: Any, allowed: tuple[str, ...]) -> dict[str, Any]:
    if not isinstance(table, dict):
        raise ctx.fail(f"expected a table, got {_describe(table)}")
    for key in table:
        if key not in allowed:
            close = difflib.get_close_matches(key, allowed, n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise ctx.sub(key).fail(f"unknown key{hint}; expected one of {', '.join(allowed)}")
    return table


def _digits(n: int) -> int:
    """Decimal digits of n > 0, from its bits: str() past 4,300 digits raises ValueError."""
    d = int(n.bit_length() * math.log10(2)) + 1
    return d - 1 if n < 10 ** (d - 1) else d


def _describe(value: Any) -> str:
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, list):
        return "a list"
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) >= 10**15:
        return f"an integer of {_digits(abs(value))} digits"
    return f"{type(value).__name__} {value!r}"


def _required(ctx: _Ctx, table: dict[str, Any], key: str) -> Any:
    if key not in table:
        raise ctx.sub(key).fail("missing required key")
    return table[key]


def _number(ctx: _Ctx, value: Any, lo: float = -math.inf, hi: float = math.inf) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ctx.fail(f"expected a number, got {_describe(value)}")
    try:
        x = float(value)
    except OverflowError:
        raise ctx.fail(f"expected a number a double can hold, got {_describe(value)}") from None
    if not math.isfinite(x):
        raise ctx.fail(f"expected a finite number, got {value}")
    if not lo <= x <= hi:
        raise ctx.fail(f"expected a number in [{lo:g}, {hi:g}], got {value:g}")
    return x


def _positive(ctx: _Ctx, value: Any, hi: float = limits.MAX_COORDINATE) -> float:
    x = _number(ctx, value, 0.0, hi)
    if x <= 0.0:
        raise ctx.fail(f"expected a positive number, got {value:g}")
    return x


def _integer(ctx: _Ctx, value: Any, lo: int, hi: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise ctx.fail(f"expected an integer, got {_describe(value)}")
    if not lo <= value <= hi:
        raise ctx.fail(f"expected an integer in [{lo}, {hi}], got {_describe(value)}")
    return value


def _bool(ctx: _Ctx, value: Any) -> bool:
    if not isinstance(value, bool):
        raise ctx.fail(f"expected true or false, got {_describe(value)}")
    return value


def _string(ctx: _Ctx, value: Any) -> str:
    if not isinstance(value, str):
        raise ctx.fail(f"expected a string, got {_describe(value)}")
    return value


def _vec3(
    ctx: _Ctx, value: Any, lo: float = -limits.MAX_COORDINATE, hi: float = limits.MAX_COORDINATE
) -> tuple[float, float, float]:
    if not isinstance(value, list) or len(value) != 3:
        raise ctx.fail(f"expected a list of 3 numbers, got {_describe(value)}")
    x, y, z = (_number(ctx.sub(i), v, lo, hi) for i, v in enumerate(value))
    return (x, y, z)


def _nonzero(ctx: _Ctx, v: tuple[float, float, float], what: str) -> None:
    if v == (0.0, 0.0, 0.0):
        raise ctx.fail(f"expected a non-zero {what}, got [0, 0, 0]")
    if math.hypot(*v) < limits.MIN_VECTOR_LENGTH:
        raise ctx.fail(
            f"expected a {what} of length at least {limits.MIN_VECTOR_LENGTH:g} (the limit),"
            f" got {math.hypot(*v):g}"
        )


def _get(table: dict[str, Any], ctx: _Ctx, key: str, read, default: Any) -> Any:
    return read(ctx.sub(key), table[key]) if key in table else default


# ---- sections ----------------------------------------------------------------


def _scene_info(ctx: _Ctx, table: dict[str, Any]) -> SceneInfo:
    _check_keys(ctx, table, _SCENE_KEYS)
    version = table.get("version", 1)
    if isinstance(version, bool) or not isinstance(version, int) or version != 1:
        raise ctx.sub("version").fail(
            f"expected 1 (the only format version, an integer), got {_describe(version)}"
        )
    title = _string(ctx.sub("title"), _required(ctx, table, "title"))
    fctx = ctx.sub("features")
    features = _required(ctx, table, "features")
    if not isinstance(features, list) or not features:
        raise fctx.fail(f"expected a non-empty list of feature words, got {_describe(features)}")
    for i, word in enumerate(features):
        if _string(fctx.sub(i), word) not in FEATURES:
            close = difflib.get_close_matches(word, FEATURES, n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise fctx.sub(i).fail(f"unknown feature '{word}'{hint}")
    description = _get(table, ctx, "description", _string, "")
    return SceneInfo(title=title, features=tuple(features), description=description)


def _camera(ctx: _Ctx, table: dict[str, Any]) -> Camera:
    _check_keys(ctx, table, _CAMERA_KEYS)
    position = _vec3(ctx.sub("position"), _required(ctx, table, "position"))
    look_at = _vec3(ctx.sub("look_at"), _required(ctx, table, "look_at"))
    up = _get(table, ctx, "up", _vec3, (0.0, 1.0, 0.0))
    _nonzero(ctx.sub("up"), up, "vector")
    fov = _number(ctx.sub("fov"), _required(ctx, table, "fov"), 0.0, 180.0)
    if not limits.MIN_FOV_DEGREES <= fov < 180.0:
        raise ctx.sub("fov").fail(
            f"expected degrees between 0 and 180, at least {limits.MIN_FOV_DEGREES:g} (the limit),"
            f" got {fov:g}"
        )
    side = limits.MAX_IMAGE_SIDE
    width = _integer(ctx.sub("width"), _required(ctx, table, "width"), 1, side)
    height = _integer(ctx.sub("height"), _required(ctx, table, "height"), 1, side)
    if width * height > limits.MAX_IMAGE_PIXELS:
        raise ctx.fail(
            f"image of {width * height} pixels exceeds the limit {limits.MAX_IMAGE_PIXELS}"
        )
    forward = tuple(b - a for a, b in zip(position, look_at, strict=True))
    if forward == (0.0, 0.0, 0.0):
        raise ctx.sub("look_at").fail("expected a point other than the camera position")
    cross = (
        up[1] * forward[2] - up[2] * forward[1],
        up[2] * forward[0] - up[0] * forward[2],
        up[0] * forward[1] - up[1] * forward[0],
    )
    if math.hypot(*cross) <= 1e-9 * math.hypot(*up) * math.hypot(*forward):
        raise ctx.sub("up").fail("expected a vector not parallel to the viewing direction")
    return Camera(position, look_at, up, fov, width, height)


def _render(ctx: _Ctx, table: dict[str, Any]) -> RenderSettings:
    _check_keys(ctx, table, _RENDER_KEYS)
    spp = _get(table, ctx, "spp", lambda c, v: _integer(c, v, 1, limits.MAX_SPP), 64)
    if math.isqrt(spp) ** 2 != spp:
        raise ctx.sub("spp").fail(f"expected a perfect square (n x n strata), got {spp}")
    max_depth = _get(table, ctx, "max_depth", lambda c, v: _integer(c, v, 1, limits.MAX_DEPTH), 4)
    background = _get(table, ctx, "background", lambda c, v: _vec3(c, v, 0.0), (0.0, 0.0, 0.0))
    falloff = _get(table, ctx, "falloff", _string, "inverse-square")
    if falloff not in FALLOFFS:
        raise ctx.sub("falloff").fail(f"expected one of {', '.join(FALLOFFS)}, got '{falloff}'")
    return RenderSettings(spp, max_depth, background, falloff)


def _materials(ctx: _Ctx, table: Any) -> dict[str, Material]:
    if not isinstance(table, dict):
        raise ctx.fail(f"expected a table of named materials, got {_describe(table)}")
    materials = {}
    for name, body in table.items():
        mctx = ctx.sub(name)
        _check_keys(mctx, body, _MATERIAL_KEYS)
        color = _vec3(mctx.sub("color"), _required(mctx, body, "color"), 0.0, 1.0)
        k = _get(body, mctx, "reflectivity", lambda c, v: _number(c, v, 0.0, 1.0), 0.0)
        mirror = _get(body, mctx, "mirror_color", lambda c, v: _vec3(c, v, 0.0, 1.0), (1.0,) * 3)
        two_sided = _get(body, mctx, "two_sided", _bool, False)
        materials[name] = Material(name, color, k, mirror, two_sided)
    return materials


def _lights(ctx: _Ctx, items: Any) -> tuple[PointLight, ...]:
    if not isinstance(items, list) or not items:
        raise ctx.fail("expected at least one [[lights]] entry")
    if len(items) > limits.MAX_LIGHTS:
        raise ctx.fail(f"{len(items)} lights exceed the limit {limits.MAX_LIGHTS}")
    lights = []
    for i, body in enumerate(items):
        lctx = ctx.sub(i)
        _check_keys(lctx, body, _LIGHT_KEYS)
        if body.get("type", "point") != "point":
            raise lctx.sub("type").fail(f"expected 'point', got {body['type']!r}")
        position = _vec3(lctx.sub("position"), _required(lctx, body, "position"))
        color = _get(
            body, lctx, "color", lambda c, v: _vec3(c, v, 0.0, limits.MAX_LIGHT_COLOR), (1.0,) * 3
        )
        intensity = _number(
            lctx.sub("intensity"), _required(lctx, body, "intensity"), 0.0, limits.MAX_INTENSITY
        )
        lights.append(PointLight(position, color, intensity))
    return tuple(lights)


def _object(ctx: _Ctx, body: Any, materials: dict[str, Material]) -> SceneObject:
    if not isinstance(body, dict):
        raise ctx.fail(f"expected a table, got {_describe(body)}")
    kind = _string(ctx.sub("type"), _required(ctx, body, "type"))
    if kind not in _OBJECT_KEYS:
        close = difflib.get_close_matches(kind, list(_OBJECT_KEYS), n=1)
        hint = f" (did you mean '{close[0]}'?)" if close else ""
        raise ctx.sub("type").fail(f"unknown object type '{kind}'{hint}")
    _check_keys(ctx, body, _OBJECT_KEYS[kind])
    material = _string(ctx.sub("material"), _required(ctx, body, "material"))
    if material not in materials:
        known = ", ".join(sorted(materials)) or "none defined"
        raise ctx.sub("material").fail(f"unknown material '{material}' (materials: {known})")
    return _OBJECT_READERS[kind](ctx, body, material)


def _sphere(ctx: _Ctx, body: dict[str, Any], material: str) -> Sphere:
    center = _vec3(ctx.sub("center"), _required(ctx, body, "center"))
    return Sphere(center, _positive(ctx.sub("radius"), _required(ctx, body, "radius")), material)


def _plane(ctx: _Ctx, body: dict[str, Any], material: str) -> Plane:
    normal = _vec3(ctx.sub("normal"), _required(ctx, body, "normal"))
    _nonzero(ctx.sub("normal"), normal, "normal")
    d = _number(ctx.sub("d"), _required(ctx, body, "d"))
    # d / |normal| is the plane's distance from the origin: a length like any coordinate.
    if abs(d) / math.hypot(*normal) > limits.MAX_COORDINATE:
        raise ctx.sub("d").fail(
            f"the plane lies {abs(d) / math.hypot(*normal):g} from the origin (d / |normal|),"
            f" beyond the coordinate limit {limits.MAX_COORDINATE:g}"
        )
    return Plane(normal, d, material)


def _cylinder(ctx: _Ctx, body: dict[str, Any], material: str) -> InfiniteCylinder | FiniteCylinder:
    radius = _positive(ctx.sub("radius"), _required(ctx, body, "radius"))
    if "axis" in body:
        for key in ("p0", "p1", "caps"):
            if key in body:
                raise ctx.sub(key).fail("an infinite cylinder (axis) takes no p0, p1 or caps")
        axis = _string(ctx.sub("axis"), body["axis"])
        if axis not in ("x", "y", "z"):
            raise ctx.sub("axis").fail(f"expected 'x', 'y' or 'z', got '{axis}'")
        center = _vec3(ctx.sub("center"), _required(ctx, body, "center"))
        return InfiniteCylinder(axis, center, radius, material)
    if "center" in body:
        raise ctx.sub("center").fail("a finite cylinder takes p0 and p1; center needs axis")
    if "p0" not in body and "p1" not in body:
        raise ctx.fail("expected either axis and center (infinite) or p0 and p1 (finite)")
    p0 = _vec3(ctx.sub("p0"), _required(ctx, body, "p0"))
    p1 = _vec3(ctx.sub("p1"), _required(ctx, body, "p1"))
    if p0 == p1:
        raise ctx.sub("p1").fail("expected a point other than p0 (zero-length cylinder)")
    caps = _get(body, ctx, "caps", _bool, False)
    return FiniteCylinder(p0, p1, radius, caps, material)


def _triangle(ctx: _Ctx, body: dict[str, Any], material: str) -> Triangle:
    vctx = ctx.sub("vertices")
    vertices = _required(ctx, body, "vertices")
    if not isinstance(vertices, list) or len(vertices) != 3:
        raise vctx.fail(f"expected a list of 3 points, got {_describe(vertices)}")
    v = tuple(_vec3(vctx.sub(i), p) for i, p in enumerate(vertices))
    if _is_degenerate(*v):
        raise vctx.fail("degenerate triangle: its vertices are collinear or repeated")
    return Triangle(v, material)


def _is_degenerate(a, b, c) -> bool:
    e1 = [b[i] - a[i] for i in range(3)]
    e2 = [c[i] - a[i] for i in range(3)]
    e3 = [c[i] - b[i] for i in range(3)]
    n = (
        e1[1] * e2[2] - e1[2] * e2[1],
        e1[2] * e2[0] - e1[0] * e2[2],
        e1[0] * e2[1] - e1[1] * e2[0],
    )
    longest = max(sum(x * x for x in e) for e in (e1, e2, e3))
    return math.hypot(*n) <= _DEGENERATE_TRIANGLE_RATIO * longest


def _mesh(ctx: _Ctx, body: dict[str, Any], material: str) -> Mesh:
    fctx = ctx.sub("file")
    name = _string(fctx, _required(ctx, body, "file"))
    if "\0" in name:
        raise fctx.fail(f"{name!r}: the file name contains a NUL character")
    folder = ctx.file.parent.resolve()
    try:
        path = (folder / name).resolve()
    except (OSError, RuntimeError) as err:  # a symlink loop, a name too long
        raise fctx.fail(f"cannot resolve '{name}': {err}") from None
    if not ctx.allow_outside and not path.is_relative_to(folder):
        raise fctx.fail(f"'{name}' leaves the scene's folder (pass --allow-outside to permit it)")
    if Path(name).suffix.lower() not in MESH_SUFFIXES:  # the name's: a link may name a device
        raise fctx.fail(f"expected a .obj or .ply mesh file, got '{name}'")
    data = _mesh_data(fctx, name, path)
    meshes = ctx.meshes
    meshes.vertices += len(data.vertices)
    meshes.triangles += data.triangles
    for what, count, limit in (
        ("vertices", meshes.vertices, limits.MAX_VERTICES),
        ("triangles", meshes.triangles, limits.MAX_TRIANGLES),
    ):
        if count > limit:
            raise fctx.fail(
                f"{name}: the scene's meshes reach {count} {what}, beyond the limit {limit}"
            )
    vertices = data.vertices
    if "transform" in body:
        vertices = _transformed(ctx.sub("transform"), body["transform"], vertices)
    return Mesh(path, vertices, data.faces, material, data.dropped)


def _transformed(ctx: _Ctx, value: Any, vertices: np.ndarray) -> np.ndarray:
    """`vertices` through the affine 4x4 `value` (row-major, column vectors)."""
    if not isinstance(value, list) or len(value) != 4:
        raise ctx.fail(f"expected 4 rows of 4 numbers, got {_describe(value)}")
    rows = []
    for i, row in enumerate(value):
        if not isinstance(row, list) or len(row) != 4:
            raise ctx.sub(i).fail(f"expected a row of 4 numbers, got {_describe(row)}")
        rows.append([_number(ctx.sub(i).sub(j), v) for j, v in enumerate(row)])
    m = np.array(rows)
    if not np.array_equal(m[3], [0.0, 0.0, 0.0, 1.0]):
        raise ctx.sub(3).fail("expected the last row [0, 0, 0, 1] (an affine transform)")
    with np.errstate(over="ignore", invalid="ignore"):  # huge entries: refused below, quietly
        det = np.linalg.det(m[:3, :3])
        if not abs(det) > _SINGULAR_TRANSFORM:
            raise ctx.fail(f"the transform flattens the mesh (determinant {det:g})")
        out = vertices @ m[:3, :3].T + m[:3, 3]
    if out.size and not np.abs(out).max() <= limits.MAX_COORDINATE:
        raise ctx.fail(f"moves vertices beyond the coordinate limit {limits.MAX_COORDINATE:g}")
    return out


def _mesh_data(fctx: _Ctx, name: str, path: Path) -> MeshData:
    """The file's mesh, read once per load however many objects name it, within what
    the scene's limits leave after its other meshes."""
    try:
        info = check_regular(path)
    except InputFileError as err:
        raise fctx.fail(f"{name}: {err}") from None
    meshes = fctx.meshes
    key = (info.st_dev, info.st_ino)
    if key in meshes.read:
        return meshes.read[key]
    try:
        data = read_mesh(
            path,
            max_vertices=limits.MAX_VERTICES - meshes.vertices,
            max_triangles=limits.MAX_TRIANGLES - meshes.triangles,
        )
    except (MeshError, InputFileError) as err:
        raise fctx.fail(f"{name}: {err}") from None
    except OSError as err:
        raise fctx.fail(f"{name}: cannot read: {err.strerror}") from None
    if data.dropped:
        warnings.warn(
            f"{fctx.file}: {fctx.key}: dropped {data.dropped} degenerate triangles of {name}",
            stacklevel=4,
        )
    meshes.read[key] = data
    return data


_OBJECT_READERS = {
    "sphere": _sphere,
    "plane": _plane,
    "cylinder": _cylinder,
    "triangle": _triangle,
    "mesh": _mesh,
}


def _gate(ctx: _Ctx, table: dict[str, Any]) -> Gate:
    _check_keys(ctx, table, _GATE_KEYS)
    unit = lambda c, v: _number(c, v, 0.0, 1.0)  # noqa: E731
    nonneg = lambda c, v: _number(c, v, 0.0)  # noqa: E731
    gate = Gate(
        ssim_min=_get(table, ctx, "ssim_min", unit, None),
        delta_e_mean_max=_get(table, ctx, "delta_e_mean_max", nonneg, None),
        delta_e_p99_max=_get(table, ctx, "delta_e_p99_max", nonneg, None),
        bias_max=_get(table, ctx, "bias_max", nonneg, None),
        flip_max=_get(table, ctx, "flip_max", unit, None),
        exposure=_get(table, ctx, "exposure", lambda c, v: _positive(c, v, 1e9), 1.0),
        reason=_get(table, ctx, "reason", _string, None),
    )
    # `flip_max` only adds a gate (there is no default to loosen), so it needs no reason.
    overrides = any(
        k in table for k in ("ssim_min", "delta_e_mean_max", "delta_e_p99_max", "bias_max")
    )
    if overrides and not (gate.reason or "").strip():
        raise ctx.sub("reason").fail("a gate override needs a reason saying why")
    return gate


# ---- the whole file ------------------------------------------------------------


_BOM = "\ufeff"


def _parse_toml(path: Path, source: bytes) -> dict[str, Any]:
    """The TOML document, its text first held to the bounds of `toml_bounds`.

    A leading UTF-8 byte-order mark is skipped: some editors write one, and TOML
    text is UTF-8 either way.
    """
    if len(source) > limits.MAX_SCENE_BYTES:
        raise SceneError(path, "", f"{len(source)} bytes exceed the limit {limits.MAX_SCENE_BYTES}")
    try:
        text = source.decode("utf-8").removeprefix(_BOM)
    except UnicodeDecodeError as err:
        raise SceneError(path, "", f"not UTF-8 text ({err.reason} at byte {err.start})") from None
    try:
        return parse_bounded_toml(text)
    except ValueError as err:
        raise SceneError(path, "", str(err)) from None


def parse_scene(path: Path, source: bytes, allow_outside: bool = False) -> Scene:
    """Validate TOML bytes read from `path` into a `Scene`; raises `SceneError`.

    Mesh files are read relative to `path`'s folder and must stay inside it
    unless `allow_outside`.
    """
    return scene_from_tree(path, source, _parse_toml(path, source), allow_outside)


def scene_from_tree(path: Path, source: bytes, doc: Any, allow_outside: bool = False) -> Scene:
    """Validate a scene tree (what `tomllib` makes of a scene file) into a `Scene`.

    `path` names the scene in errors and is the folder mesh files are read from;
    `source` is the bytes that identify it for caches.
    """
    ctx = _Ctx(path, allow_outside=allow_outside)
    _check_keys(ctx, doc, _SECTIONS)
    for section in ("scene", "camera"):
        if section not in doc:
            raise ctx.sub(section).fail(f"missing required section [{section}]")
    info = _scene_info(ctx.sub("scene"), doc["scene"])
    camera = _camera(ctx.sub("camera"), doc["camera"])
    render = _render(ctx.sub("render"), doc.get("render", {}))
    materials = _materials(ctx.sub("materials"), doc.get("materials", {}))
    lights = _lights(ctx.sub("lights"), doc.get("lights"))
    octx = ctx.sub("objects")
    items = doc.get("objects")
    if not isinstance(items, list) or not items:
        raise octx.fail("expected at least one [[objects]] entry")
    if len(items) > limits.MAX_OBJECTS:
        raise octx.fail(f"{len(items)} objects exceed the limit {limits.MAX_OBJECTS}")
    objects = tuple(_object(octx.sub(i), body, materials) for i, body in enumerate(items))
    gate = _gate(ctx.sub("gate"), doc["gate"]) if "gate" in doc else Gate()
    return Scene(path, source, info, camera, render, materials, lights, objects, gate)


def load_scene(
    path: str | Path, allow_outside: bool = False, parameters: dict[str, str] | None = None
) -> Scene:
    """Read and validate a scene file: TOML, or Mitsuba 3 XML (``.xml``, the subset of
    docs/mitsuba-xml.md); see `parse_scene` for `allow_outside`. `parameters` give an
    XML scene's ``$name`` values (Mitsuba's ``-D name=value``); a TOML scene has none.

    Examples
    --------
    >>> scene = load_scene("scenes/sphere-one-light.toml")  # doctest: +SKIP
    >>> scene.camera.width
    320
    >>> scene = load_scene("scene.xml", parameters={"spp": "4"})  # doctest: +SKIP
    """
    path = Path(path)
    if path.suffix.lower() == ".xml":
        from .xml_scene import load_xml_scene

        return load_xml_scene(path, allow_outside, parameters)
    if parameters:
        names = ", ".join(sorted(parameters))
        raise SceneError(path, "", f"parameters ({names}) apply only to Mitsuba XML scenes")
    try:
        source = read_bounded(path, limits.MAX_SCENE_BYTES)
    except InputFileError as err:
        raise SceneError(path, "", str(err)) from None
    except OSError as err:
        raise SceneError(path, "", f"cannot read: {err.strerror}") from None
    return parse_scene(path, source, allow_outside)


def load_dict(
    spec: dict[str, Any], path: str | Path = "<dict>", allow_outside: bool = False
) -> Scene:
    """Validate a scene given as a Python dictionary into a `Scene`.

    `spec` is the scene format's tree, as `tomllib` reads a scene file (the
    sections ``scene``, ``camera``, ...); or, when ``spec["type"] == "scene"``,
    a Mitsuba scene dictionary in ``mi.load_dict``'s form, mapped as XML is
    (docs/mitsuba-xml.md). Mesh files are read relative to `path`'s folder (the
    working folder by default), and `path` names the scene in errors.

    Examples
    --------
    >>> scene = load_dict({"scene": {"title": "t", "features": ["sphere"]}, ...})  # doctest: +SKIP
    >>> scene = load_dict({"type": "scene", "sensor": {...}, ...})  # doctest: +SKIP
    """
    path = Path(path)
    if isinstance(spec, dict) and spec.get("type") == "scene":
        from .xml_scene import scene_from_mitsuba

        return scene_from_mitsuba(spec, path, b"", allow_outside)
    try:
        source = json.dumps(spec, sort_keys=True, default=repr).encode()
    except (TypeError, ValueError) as err:
        raise SceneError(path, "", f"expected a tree of tables, lists and values: {err}") from None
    return scene_from_tree(path, source, spec, allow_outside)
