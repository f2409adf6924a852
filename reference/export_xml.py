"""The scene as a Mitsuba 3 XML file, the same scene `scene_to_dict` builds.

Triangles and meshes are written as binary PLY files beside the XML and loaded
with the `ply` plugin with `face_normals = true` (without it Mitsuba would
compute smooth vertex normals, which the model does not have). Where stock
Mitsuba computes the model exactly (no reflection, inverse-square falloff) the
integrator is `path` with `max_depth = 2`, so the file renders in plain
Mitsuba; otherwise it names the project's Python plugin `whitted_ref`, which
must be registered (`reference.integrator.register()`) before loading. Load
it with ``mi.load_file(path, optimize=False)``: the default optimisation merges
meshes that share a BSDF into one shape with an empty id, which `whitted_ref`
refuses (it cannot name that shape's primitive kind). Every file is built in
memory and checked first (none may be an input of the scene: its TOML or a
mesh file), then written to a temporary name and moved into place.

The XML embeds the source model (`tracer.embedded_model`: the scene's tree
as JSON in one comment, with a digest of the rest of the file), and meshes
are written in float64, so `tracer.load_scene` of the file gives back an
equal scene while the file is as exported.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from pathlib import Path

import mitsuba as mi
import numpy as np

from reference.convert import MeshData, scene_to_dict, shape_id, whitted_dict
from reference.variant import choose_variant
from tracer.atomic import write_bytes_atomic
from tracer.embedded_model import with_model
from tracer.outputs import check_output, scene_inputs
from tracer.scene import Mesh, Scene
from tracer.scene_tree import scene_tree

XML_VERSION = "3.0.0"
# Stock `path` at max_depth 2 is direct light only: Mitsuba's depth counts one more.
STOCK_PATH = {"type": "path", "max_depth": 2}
_TAG = {
    "perspective": "sensor",
    "hdrfilm": "film",
    "box": "rfilter",
    "stratified": "sampler",
    "independent": "sampler",
    "multijitter": "sampler",
    "point": "emitter",
    "sphere": "shape",
    "cylinder": "shape",
    "disk": "shape",
    "rectangle": "shape",
    "ply": "shape",
    "diffuse": "bsdf",
    "conductor": "bsdf",
    "blendbsdf": "bsdf",
    "twosided": "bsdf",
    "path": "integrator",
    "whitted_ref": "integrator",
}


def _numbers(values) -> str:
    return ", ".join(repr(float(v)) for v in values)


def _property(parent: ET.Element, name: str, value, top: bool) -> None:
    if isinstance(value, dict) and value.get("type") == "rgb":
        ET.SubElement(parent, "rgb", name=name, value=_numbers(value["value"]))
    elif isinstance(value, dict):
        _plugin(parent, name, value, top)
    elif isinstance(value, mi.ScalarTransform4f):
        rows = np.array(value.matrix, dtype=float).ravel()
        ET.SubElement(ET.SubElement(parent, "transform", name=name), "matrix", value=_numbers(rows))
    elif isinstance(value, bool):
        ET.SubElement(parent, "boolean", name=name, value=str(value).lower())
    elif isinstance(value, int):
        ET.SubElement(parent, "integer", name=name, value=str(value))
    elif isinstance(value, float):
        ET.SubElement(parent, "float", name=name, value=repr(value))
    elif isinstance(value, str):
        ET.SubElement(parent, "string", name=name, value=value)
    elif isinstance(value, list | tuple) and len(value) == 3:
        ET.SubElement(parent, "point", name=name, value=_numbers(value))
    else:
        raise TypeError(f"cannot write {name}={value!r} as Mitsuba XML")


def _plugin(parent: ET.Element, key: str, spec: dict, top: bool) -> None:
    # Scene children keep their key as id (the integrator finds shapes by id).
    attributes = {"type": spec["type"], ("id" if top else "name"): key}
    element = ET.SubElement(parent, _TAG[spec["type"]], attributes)
    for name, value in spec.items():
        if name != "type":
            _property(element, name, value, top=False)


def ply_bytes(vertices: np.ndarray, faces: np.ndarray, double: bool = False) -> bytes:
    """A binary little-endian PLY (float xyz, or `double`; int vertex_indices)."""
    kind, dtype = ("double", "<f8") if double else ("float", "<f4")
    header = (
        "ply\nformat binary_little_endian 1.0\n"
        f"element vertex {len(vertices)}\n"
        f"property {kind} x\nproperty {kind} y\nproperty {kind} z\n"
        f"element face {len(faces)}\n"
        "property list uchar int vertex_indices\nend_header\n"
    )
    rows = np.zeros(len(faces), dtype=[("n", "u1"), ("v", "<i4", (3,))])
    rows["n"], rows["v"] = 3, faces
    body = np.ascontiguousarray(vertices, dtype=dtype).tobytes() + rows.tobytes()
    return header.encode("ascii") + body


def exported_integrator(scene: Scene) -> dict:
    """Stock `path` (max_depth 2) where it computes the model, else `whitted_ref`."""
    if scene.has_reflection or scene.render.falloff != "inverse-square":
        return whitted_dict(scene)
    return STOCK_PATH


def export_files(
    scene: Scene, path: str | os.PathLike, spp: int | None = None
) -> dict[Path, bytes]:
    """The files `export_xml` writes: each PLY file, then the XML at `path` last (it names them)."""
    choose_variant(mi.variant())
    path = Path(path)
    files: dict[Path, bytes] = {}  # every file, built before any is written

    meshes = {shape_id(i, o.kind): i for i, o in enumerate(scene.objects) if isinstance(o, Mesh)}
    mesh_files: dict[int, str] = {}

    def ply_shape(data: MeshData, bsdf: dict) -> dict:
        name = f"{path.stem}_{data.shape_id}.ply"
        index = meshes.get(data.shape_id)
        if index is None:
            files[path.parent / name] = ply_bytes(data.vertices, data.faces)
        else:  # float64, so that the embedded model reads back the scene's own vertices
            mesh_files[index] = name
            obj = scene.objects[index]
            files[path.parent / name] = ply_bytes(obj.vertices, obj.faces, double=True)
        return {"type": "ply", "filename": name, "face_normals": True, "bsdf": bsdf}

    spp = int(spp or scene.render.spp)
    integrator = exported_integrator(scene)
    spec = scene_to_dict(scene, spp, integrator=integrator, mesh_builder=ply_shape)
    root = ET.Element("scene", version=XML_VERSION)
    root.append(ET.Comment(f" {scene.info.title} (exported from {scene.path.name}) "))
    if integrator is not STOCK_PATH:
        root.append(
            ET.Comment(
                " whitted_ref is the project's Python integrator plugin: call "
                "reference.integrator.register() before mi.load_file, and load "
                "with optimize=False (merged meshes lose their ids) "
            )
        )
    else:
        root.append(
            ET.Comment(
                " stock path at max_depth 2 computes the model here (no reflection); "
                "the references use the Python Whitted integrator plugin whitted_ref "
            )
        )
    for key, value in spec.items():
        if key != "type":
            _property(root, key, value, top=True)
    ET.indent(root)
    body = ET.tostring(root, encoding="utf-8", xml_declaration=True) + b"\n"
    files[path] = with_model(body, scene_tree(scene, mesh_files))
    return files


def export_xml(
    scene: Scene, path: str | os.PathLike, spp: int | None = None, option: str | None = None
) -> Path:
    """Write `scene` as Mitsuba XML to `path`, meshes as PLY files beside it.

    Parameters
    ----------
    scene
        The validated scene model.
    path
        The XML file to write; PLY files are named `<stem>_<shape id>.ply`.
    spp
        Samples per pixel in the sampler; default `scene.render.spp`.
    option
        The command-line option that named `path`, for error messages.

    Returns
    -------
    Path
        The XML file written.

    Examples
    --------
    >>> mi.load_file(str(export_xml(scene, "scene.xml")), optimize=False)  # doctest: +SKIP
    """
    files = export_files(scene, path, spp)
    inputs = scene_inputs(scene)
    for target in files:
        check_output(target, inputs, option)
    for target, data in files.items():  # the XML last: it names the PLY files
        write_bytes_atomic(target, data, option)
    return Path(path)
