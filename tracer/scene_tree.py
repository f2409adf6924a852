"""A `Scene` back as the scene format's tree (what `tracer.load_dict` validates).

`tracer export` embeds this tree in the XML it writes (`tracer.embedded_model`),
so import gives back an equal scene. A mesh object names the file given for it
by `mesh_files` (export writes each mesh's vertices there in float64), with no
transform: its vertices are already where the scene has them.
"""

from __future__ import annotations

from dataclasses import asdict
from typing import Any

from .scene import FiniteCylinder, InfiniteCylinder, Mesh, Plane, Scene, Sphere, Triangle


def _object(obj, mesh_file: str | None) -> dict[str, Any]:
    if isinstance(obj, Sphere):
        body = {"type": "sphere", "center": list(obj.center), "radius": obj.radius}
    elif isinstance(obj, Plane):
        body = {"type": "plane", "normal": list(obj.normal), "d": obj.d}
    elif isinstance(obj, InfiniteCylinder):
        body = {
            "type": "cylinder",
            "axis": obj.axis,
            "center": list(obj.center),
            "radius": obj.radius,
        }
    elif isinstance(obj, FiniteCylinder):
        body = {
            "type": "cylinder",
            "p0": list(obj.p0),
            "p1": list(obj.p1),
            "radius": obj.radius,
            "caps": obj.caps,
        }
    elif isinstance(obj, Triangle):
        body = {"type": "triangle", "vertices": [list(v) for v in obj.vertices]}
    elif isinstance(obj, Mesh):
        body = {"type": "mesh", "file": mesh_file}
    else:
        raise TypeError(f"no tree form for {type(obj).__name__}")
    return {**body, "material": obj.material}


def scene_tree(scene: Scene, mesh_files: dict[int, str] | None = None) -> dict[str, Any]:
    """The tree of `scene`; `mesh_files` maps each mesh object's index to its file name."""
    mesh_files = mesh_files or {}
    info = scene.info
    gate = {k: v for k, v in asdict(scene.gate).items() if v is not None}
    tree: dict[str, Any] = {
        "scene": {
            "version": info.version,
            "title": info.title,
            "features": list(info.features),
            "description": info.description,
        },
        "camera": {
            k: list(v) if isinstance(v, tuple) else v for k, v in asdict(scene.camera).items()
        },
        "render": {
            "spp": scene.render.spp,
            "max_depth": scene.render.max_depth,
            "background": list(scene.render.background),
            "falloff": scene.render.falloff,
        },
        "materials": {
            name: {
                "color": list(m.color),
                "reflectivity": m.reflectivity,
                "mirror_color": list(m.mirror_color),
                "two_sided": m.two_sided,
            }
            for name, m in scene.materials.items()
        },
        "lights": [
            {
                "type": "point",
                "position": list(x.position),
                "color": list(x.color),
                "intensity": x.intensity,
            }
            for x in scene.lights
        ],
        "objects": [_object(o, mesh_files.get(i)) for i, o in enumerate(scene.objects)],
    }
    if gate != {"exposure": 1.0}:
        tree["gate"] = gate
    return tree
