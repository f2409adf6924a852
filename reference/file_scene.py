"""A Mitsuba XML scene as Mitsuba itself reads it, rendered with the Whitted integrator.

`tracer conform scene.xml` (and `tracer render scene.xml --renderer mitsuba`)
judge the tracer against Mitsuba's reading of the user's own file, not against
a re-export of what the import made of it: ``mi.load_file`` reads the file
(with the scene's ``-D`` parameters), and its sensor (film, filter, sampler
kind), shapes and emitters are put in a new scene whose integrator is
`whitted_ref` (the file's own integrator is not used: the reference computes
the model, see docs/mitsuba-xml.md).

The masks need each shape's primitive kind and each light's index in the
model. A file `tracer export` wrote keeps the ids of `reference.convert`, so
those name the kinds; another file's shapes are named by their Mitsuba type
(a disk or rectangle is the triangles the import makes of it, an `obj` or
`ply` a mesh). Emitters are matched to the model's lights by position.

The scene's `source` (every file read, and the parameters) is the cache key's
record of the file; the file is read again here, and a file changed since the
scene was loaded is refused rather than rendered under the old key.
"""

from __future__ import annotations

import mitsuba as mi
import numpy as np

from reference.convert import light_id, shape_kinds, whitted_dict
from tracer.errors import SceneError
from tracer.scene import KIND_CODE, Scene

# Model kind of a shape of a foreign file, by Mitsuba's shape type.
_KIND_OF_TYPE = {
    "Sphere": "sphere",
    "Cylinder": "cylinder-finite",
    "Disk": "triangle",
    "Rectangle": "triangle",
    "Mesh": "mesh",
}
# A light's position in the model and in Mitsuba differ by float32 rounding only
# (relative to the scene's extent, floored at one unit).
LIGHT_MATCH_RTOL = 1e-5


def _check_unchanged(scene: Scene) -> None:
    from tracer.xml_scene import xml_source

    if xml_source(scene.path, dict(scene.parameters)) != scene.source:
        raise SceneError(scene.path, "", "changed since it was loaded; load it again")


def _shape_ids(scene: Scene, shapes: list) -> tuple[list[str], dict[str, int]]:
    """An id per Mitsuba shape, and the kind code of each id."""
    exported = shape_kinds(scene)
    ids = [s.id() for s in shapes]
    if len(set(ids)) == len(ids) and set(ids) == set(exported):
        return ids, exported
    kinds: dict[str, int] = {}
    for i, shape in enumerate(shapes):
        name = mi.ShapeType(shape.shape_type()).name
        if name not in _KIND_OF_TYPE:
            raise SceneError(scene.path, "", f"Mitsuba shape type {name} has no model kind")
        kinds[f"shape{i:04d}"] = KIND_CODE[_KIND_OF_TYPE[name]]
    return list(kinds), kinds


def _light_order(scene: Scene, emitters: list) -> list[int]:
    """For each model light, the index of the Mitsuba emitter at its position."""
    found = [np.ravel(np.array(mi.traverse(e)["position"], dtype=float)) for e in emitters]
    if len(found) != len(scene.lights):
        raise RuntimeError(f"Mitsuba reads {len(found)} emitters, the model {len(scene.lights)}")
    order: list[int] = []
    for light in scene.lights:
        want = np.asarray(light.position, dtype=float)
        tolerance = LIGHT_MATCH_RTOL * max(1.0, float(np.abs(want).max()))
        free = [i for i in range(len(found)) if i not in order]
        best = min(free, key=lambda i: float(np.linalg.norm(found[i] - want)))
        if not np.linalg.norm(found[best] - want) <= tolerance:
            raise RuntimeError(f"no Mitsuba emitter at the model's light {list(want)}")
        order.append(best)
    return order


def file_scene(scene: Scene):
    """The Mitsuba scene of `scene`'s own XML file, with `whitted_ref` as its integrator.

    `whitted_ref` must be registered (`reference.integrator.register`) first.
    The sensor's own sampler kind and sample count stay; `mi.render(spp=, seed=)`
    sets the count and seed of each pass.
    """
    _check_unchanged(scene)
    loaded = mi.load_file(str(scene.path), optimize=False, **dict(scene.parameters))
    shapes, emitters = list(loaded.shapes()), list(loaded.emitters())
    ids, kinds = _shape_ids(scene, shapes)
    integrator = whitted_dict(scene)
    integrator["shape_kinds"] = ",".join(f"{k}={v}" for k, v in kinds.items())
    spec = {"type": "scene", "integrator": integrator, "embree_use_robust_intersections": True}
    spec["sensor"] = loaded.sensors()[0]
    spec.update(zip(ids, shapes, strict=True))
    for index, emitter in enumerate(_light_order(scene, emitters)):
        spec[light_id(index)] = emitters[emitter]
    return mi.load_dict(spec, optimize=False)


def sampler_kind(mi_scene) -> str:
    """`stratified`, `independent`, ... : the kind of the scene's sensor's sampler."""
    name = mi_scene.sensors()[0].sampler().class_name()
    return name.removesuffix("Sampler").lower()
