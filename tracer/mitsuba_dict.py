"""A Mitsuba scene dictionary (``mi.load_dict``'s form, or a read XML file) as the
scene format's tree, which `tracer.loader` then validates as it does TOML.

| Mitsuba                                | scene format                                  |
|----------------------------------------|-----------------------------------------------|
| `perspective` fov, fov_axis, to_world  | [camera] fov across the width, position,      |
|                                        | look_at, up (the lookat, or to_world's frame) |
| `hdrfilm` width, height (768 x 576)    | camera width, height                          |
| `box` rfilter                          | the model's box filter (others: a warning)    |
| sampler sample_count (4)               | [render] spp, rounded up to n x n strata      |
| `path` / `direct` max_depth            | [render] max_depth = Mitsuba's - 1            |
| `point` position / to_world, intensity | [[lights]] position, color = intensity        |
| shapes, BSDFs                          | `tracer.mitsuba_shapes`, `tracer.mitsuba_bsdf`|

Title and features are not in Mitsuba's format: the title is the file's name
and the features are those the content shows (primitive kinds, lights,
two-sided, reflection, blend); shadows and interreflection are not guessed here
(`tracer conform` adds what a probe render shows: harness.scene_files).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from . import limits
from . import mitsuba_plugins as mp
from . import mitsuba_shapes as shapes
from .mitsuba_bsdf import BsdfReader
from .mitsuba_xml import WHERE, Where

# A camera to_world must be a rotation and a move (Mitsuba's look_at frame): its columns
# orthonormal within this, which float32 transforms (Mitsuba's scalar variants) meet.
CAMERA_FRAME_TOLERANCE = 1e-5
# Mitsuba's hdrfilm size when none is given.
DEFAULT_FILM = (768, 576)
# Mitsuba's `path` max_depth -1 means unbounded; the model's depth is finite.
UNBOUNDED_DEPTH = limits.MAX_DEPTH
_DEFAULT_MATERIAL = "_mitsuba_default"
# Scene properties that change no image of the model (how Embree intersects).
_SCENE_PROPERTIES = ("embree_use_robust_intersections",)
_NO_BOX = (
    "no rfilter: Mitsuba's default gaussian weighs samples across about 2 pixels; the model"
    " box-filters each pixel (a slightly sharper image)"
)


@dataclass
class Mapped:
    """The tree, where each of its entries came from, and notes for the description."""

    tree: dict[str, Any]
    where: dict[str, Where] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)


def _warn(at: Where, message: str) -> None:
    warnings.warn(f"{at.file}: {at.key}: {at.tag} '{at.type}': {message}", stacklevel=4)


def _fov_x(at: Where, fov: float, axis: str, width: int, height: int) -> float:
    """Mitsuba's fov along `axis` as the model's fov across the width."""
    if axis in ("smaller", "larger"):
        axis = "x" if (width <= height) == (axis == "smaller") else "y"
    ratio = {"x": 1.0, "y": width / height, "diagonal": width / math.hypot(width, height)}
    if axis not in ratio:
        raise at.fail(f"fov_axis '{axis}': expected x, y, diagonal, smaller or larger")
    if not 0.0 < fov < 180.0:
        raise at.fail(f"'fov': expected degrees between 0 and 180, got {fov:g}")
    return math.degrees(2.0 * math.atan(math.tan(math.radians(fov) / 2.0) * ratio[axis]))


def _frame(at: Where, spec: dict) -> dict:
    """position, look_at, up of the sensor's to_world."""
    m, found = mp.matrix(spec, at, "to_world")
    if found is not None and found.lookat is not None:
        origin, target, up = found.lookat
        return {"position": list(origin), "look_at": list(target), "up": list(up)}
    frame = m[:3, :3]
    if not np.allclose(frame.T @ frame, np.eye(3), atol=CAMERA_FRAME_TOLERANCE):
        raise at.fail(
            "to_world scales or shears the camera: the model's camera is Mitsuba's"
            " look_at frame (a rotation and a move)"
        )
    if np.linalg.det(frame) < 0:
        raise at.fail(
            "to_world mirrors the image (a negative scale), which the model's look_at camera cannot"
        )
    position = m[:3, 3]
    return {
        "position": position.tolist(),
        "look_at": (position + frame[:, 2]).tolist(),
        "up": frame[:, 1].tolist(),
    }


class _Mapper:
    def __init__(self, file: Path, spec: dict, folder: Path) -> None:
        self.file = file
        self.spec = spec
        self.folder = folder
        self.out = Mapped({})
        self.bsdfs = BsdfReader(file, spec)
        self.materials: dict[str, dict] = {}
        self.vertex_normals: list[Where] = []

    def at(self, spec: dict, key: str) -> Where:
        return mp.where(spec, key, self.file)

    # ---- the camera, film, sampler and integrator --------------------------
    def sensor(self, key: str, spec: dict) -> None:
        at = self.at(spec, key)
        if spec["type"] != "perspective":
            raise mp.refuse(at, "sensors: perspective")
        mp.check_properties(
            spec,
            at,
            (
                "fov",
                "fov_axis",
                "to_world",
                "near_clip",
                "far_clip",
                "principal_point_offset_x",
                "principal_point_offset_y",
            ),
        )
        if "fov" not in spec:
            raise at.fail("expected 'fov' (focal_length is not in the subset)")
        for offset in ("principal_point_offset_x", "principal_point_offset_y"):
            if mp.number(spec, at, offset, 0.0) != 0.0:
                raise at.fail(f"'{offset}': the model's image is centred on the view axis")
        width, height = self.film(spec, key)
        fov = _fov_x(
            at, mp.number(spec, at, "fov", 0.0), mp.string(spec, at, "fov_axis", "x"), width, height
        )
        self.out.tree["camera"] = {**_frame(at, spec), "fov": fov, "width": width, "height": height}
        self.out.where["camera"] = at
        self.sampler(spec, key)

    def film(self, sensor: dict, key: str) -> tuple[int, int]:
        films = mp.children(sensor, "film")
        if not films:
            _warn(self.at(sensor, key), _NO_BOX + " (no film: Mitsuba's default hdrfilm)")
            return DEFAULT_FILM
        name, spec = films[0]
        at = self.at(spec, f"{key}.{name}")
        if spec["type"] != "hdrfilm":
            raise mp.refuse(at, "films: hdrfilm")
        mp.check_properties(
            spec,
            at,
            (
                "width",
                "height",
                "pixel_format",
                "component_format",
                "file_format",
                "sample_border",
                "banner",
            ),
        )
        for crop in ("crop_offset_x", "crop_offset_y", "crop_width", "crop_height"):
            if crop in spec:
                raise at.fail(f"'{crop}': a cropped film is not in the subset")
        filters = mp.children(spec, "rfilter")
        if not filters:
            _warn(at, _NO_BOX)
        for fname, f in filters:
            fat = self.at(f, f"{key}.{name}.{fname}")
            if f["type"] != "box":
                _warn(
                    fat,
                    "the model box-filters each pixel; Mitsuba's filter weighs samples"
                    " across neighbouring pixels (a slightly blurred image)",
                )
        width = mp.integer(spec, at, "width", DEFAULT_FILM[0])
        return width, mp.integer(spec, at, "height", DEFAULT_FILM[1])

    def sampler(self, sensor: dict, key: str) -> None:
        samplers = mp.children(sensor, "sampler")
        if not samplers:
            return
        name, spec = samplers[0]
        at = self.at(spec, f"{key}.{name}")
        if spec["type"] not in ("independent", "stratified", "multijitter"):
            raise mp.refuse(at, "samplers: independent, stratified, multijitter")
        mp.check_properties(spec, at, ("sample_count", "seed", "jitter"))
        count = mp.integer(spec, at, "sample_count", 4)
        strata = math.isqrt(max(count, 1) - 1) + 1 if count > 0 else 0
        if strata * strata != count and count > 0:
            _warn(
                at,
                f"sample_count {count} rounded up to {strata * strata} (the model"
                f" stratifies {strata} x {strata}, as Mitsuba's stratified sampler rounds)",
            )
        self.out.tree.setdefault("render", {})["spp"] = strata * strata if count > 0 else count
        self.out.where["render"] = at

    def integrator(self, key: str, spec: dict) -> None:
        at = self.at(spec, key)
        kind = spec["type"]
        if kind not in ("path", "direct", "whitted_ref"):
            raise mp.refuse(at, "integrators: path, direct (the model's own is Whitted's)")
        if kind == "direct":
            mp.check_properties(spec, at, ("emitter_samples", "bsdf_samples", "hide_emitters"))
            depth = 1
        elif kind == "path":
            mp.check_properties(spec, at, ("max_depth", "rr_depth", "hide_emitters"))
            given = mp.integer(spec, at, "max_depth", -1)
            depth = UNBOUNDED_DEPTH if given < 0 else given - 1
            if given < 0 or given > 2:
                _warn(
                    at,
                    "the model follows mirror bounces only: the diffuse"
                    " interreflection Mitsuba's path adds is not rendered",
                )
        else:
            mp.check_properties(
                spec,
                at,
                (
                    "max_depth",
                    "falloff",
                    "background",
                    "shape_kinds",
                    "light_count",
                    "aovs",
                    "masks",
                ),
            )
            depth = mp.integer(spec, at, "max_depth", 4)
            self._whitted_settings(spec, at)
        self.out.tree.setdefault("render", {})["max_depth"] = depth

    def _whitted_settings(self, spec: dict, at: mp.Where) -> None:
        """The model's own settings that `whitted_ref` carries: falloff and background
        (the validator then checks their values as it checks a TOML file's)."""
        render = self.out.tree.setdefault("render", {})
        render["falloff"] = mp.string(spec, at, "falloff", "inverse-square")
        text = mp.string(spec, at, "background", "0,0,0")
        try:
            render["background"] = [float(v) for v in text.split(",")]
        except ValueError:
            raise at.fail(f"'background': expected 'r,g,b', got {text!r}") from None

    # ---- lights, materials, shapes ----------------------------------------
    def emitter(self, key: str, spec: dict) -> None:
        at = self.at(spec, key)
        if spec["type"] != "point":
            raise mp.refuse(at, "emitters: point")
        mp.check_properties(spec, at, ("position", "to_world", "intensity"))
        m, _ = mp.matrix(spec, at, "to_world")
        position = np.asarray(mp.vec3(spec, at, "position", (0.0, 0.0, 0.0))) + m[:3, 3]
        rgb = mp.rgb(spec, at, "intensity", 1.0, emitted=True)
        scale = max(rgb) if max(rgb) > limits.MAX_LIGHT_COLOR else 1.0
        light = {
            "position": position.tolist(),
            "color": [c / scale for c in rgb],
            "intensity": scale,
        }
        lights = self.out.tree.setdefault("lights", [])
        self.out.where[f"lights[{len(lights)}]"] = at
        lights.append(light)

    def material_of(self, shape: dict, key: str) -> str:
        bsdfs = mp.children(shape, "bsdf")
        if not bsdfs:  # Mitsuba's default BSDF: diffuse, reflectance 0.5
            self.materials.setdefault(
                _DEFAULT_MATERIAL, self.bsdfs.material({"type": "diffuse"}, key)
            )
            return _DEFAULT_MATERIAL
        if len(bsdfs) > 1:  # Mitsuba refuses it too ("a single BSDF child ... per shape")
            raise self.at(shape, key).fail(f"a shape takes one BSDF, this one has {len(bsdfs)}")
        name, bsdf = bsdfs[0]
        target, _ = self.bsdfs.resolve(bsdf, f"{key}.{name}")
        material = str(target.get("id") or bsdf.get("id") or f"material{len(self.materials)}")
        if material not in self.materials:
            self.materials[material] = self.bsdfs.material(bsdf, f"{key}.{name}")
            self.out.where[f"materials.{material}"] = self.at(target, material)
        return material

    def shape(self, key: str, spec: dict) -> None:
        at = self.at(spec, key)
        if mp.children(spec, "emitter"):
            raise at.fail("an area light (an emitter inside a shape) is not in the subset")
        material = self.material_of(spec, key)
        made = self._shape_objects(spec, at)
        objects = self.out.tree.setdefault("objects", [])
        for obj in made:
            self.out.where[f"objects[{len(objects)}]"] = at
            objects.append({**obj, "material": material})

    def _shape_objects(self, spec: dict, at: Where) -> list[dict]:
        kind = spec["type"]
        plain = {k: v for k, v in spec.items() if not (mp.is_plugin(v) and k != WHERE)}
        if kind == "sphere":
            return [shapes.sphere(plain, at)]
        if kind == "cylinder":
            return [shapes.cylinder(plain, at)]
        if kind == "rectangle":
            return shapes.rectangle(plain, at)
        if kind == "disk":
            if "camera" not in self.out.tree:
                raise at.fail("a disk needs the sensor first (its polygon is sized to the view)")
            tris, sides, error = shapes.disk(plain, at, self.out.tree["camera"])
            self.out.notes.append(
                f"disk at {at.key} as {sides} triangles (edge within {error:.2g} px of the circle)"
            )
            if error > shapes.DISK_EDGE_PIXELS:
                _warn(at, f"its {sides}-sided polygon departs {error:.2g} px from the circle")
            return tris
        if kind in ("ply", "obj"):
            obj, smooth = shapes.mesh(plain, at, self.folder)
            if smooth:
                self.vertex_normals.append(at)
            return [obj]
        raise mp.refuse(at, "shapes: sphere, cylinder, disk, rectangle, ply, obj")


_HANDLERS = {"sensor": "sensor", "integrator": "integrator", "emitter": "emitter", "shape": "shape"}


def _features(tree: dict, materials: dict[str, dict]) -> list[str]:
    objects = tree.get("objects", [])
    kinds = {
        "sphere": "sphere",
        "cylinder": "cylinder-finite",
        "triangle": "triangle",
        "mesh": "mesh",
    }
    found = [kinds[o["type"]] for o in objects]
    used = [materials[o["material"]] for o in objects]
    lights = tree.get("lights", [])
    found += ["point-light"] if lights else []
    found += ["multi-light"] if len(lights) > 1 else []
    found += ["coloured-light"] if any(len(set(light["color"])) > 1 for light in lights) else []
    found += ["two-sided"] if any(m["two_sided"] for m in used) else []
    found += ["reflection"] if any(m["reflectivity"] > 0 for m in used) else []
    found += ["blend"] if any(0 < m["reflectivity"] < 1 for m in used) else []
    return list(dict.fromkeys(found))


def scene_tree(spec: dict, file: Path) -> Mapped:
    """The scene format's tree of Mitsuba scene dictionary `spec` read from `file`."""
    if spec.get("type") != "scene":
        raise mp.where(spec, "type", file, "scene").fail("expected type 'scene' at the top")
    mapper = _Mapper(file, spec, file.parent)
    ordered = sorted(
        ((k, v) for k, v in spec.items() if mp.is_plugin(v)),
        key=lambda kv: mp.category(kv[1]) != "sensor",  # the sensor first: disks need it
    )
    for key, value in ordered:
        tag = mp.category(value)
        if tag in _HANDLERS:
            getattr(mapper, _HANDLERS[tag])(key, value)
        elif tag != "bsdf":  # named BSDFs are read where a shape refers to them
            raise mp.refuse(mapper.at(value, key))
    for key, value in spec.items():
        if key not in ("type", WHERE, *_SCENE_PROPERTIES) and not mp.is_plugin(value):
            raise mp.where(spec, key, file, "scene").fail(f"property '{key}' is not in the subset")
    if mapper.vertex_normals:
        at = mapper.vertex_normals[0]
        _warn(
            at,
            "face_normals is not true: Mitsuba shades with vertex normals, the model"
            " with face normals (set face_normals=true for an exact match)",
        )
    tree = mapper.out.tree
    tree["materials"] = mapper.materials
    notes = "; ".join(mapper.out.notes)
    tree["scene"] = {
        "title": file.name,
        "features": _features(tree, mapper.materials) or ["point-light"],
        "description": f"imported from Mitsuba{': ' + notes if notes else ''}",
    }
    return mapper.out
