"""The scene as a Mitsuba 3 XML file, the same scene `scene_to_dict` builds.

Triangles and meshes are written as binary PLY files beside the XML and loaded
with the `ply` plugin with `face_normals = true` (without it Mitsuba would
compute smooth vertex normals, which the model does not have). The file renders
to a plain RGB image in stock Mitsuba (``mitsuba scene.xml``, or
``mi.load_file`` + ``mi.render``): its integrator is Mitsuba's own `path`.
That is exact where the model has no reflection, inverse-square falloff and a
black background (`max_depth = 2`: direct light only); otherwise
`stock_differences` says what differs, in a comment of the file and, from
`tracer export`, on the terminal. `integrator="whitted_ref"` writes the
project's Python plugin instead (exact everywhere; `masks = false`, so the
image is RGB only), which must be registered (`reference.integrator.register()`)
before ``mi.load_file``. Every file is built in memory and checked first (none
may be an input of the scene: its TOML or a mesh file), then written to a
temporary name and moved into place.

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

from reference.convert import (
    WHITTED_INTEGRATOR,
    MeshData,
    scene_to_dict,
    shape_id,
    whitted_dict,
)
from reference.variant import choose_variant
from tracer.atomic import write_bytes_atomic
from tracer.embedded_model import with_model
from tracer.outputs import check_output, scene_inputs
from tracer.scene import Mesh, Scene
from tracer.scene_tree import scene_tree

XML_VERSION = "3.0.0"
# Stock `path` at max_depth 2 is direct light only: Mitsuba's depth counts one more.
STOCK_DIRECT_DEPTH = 2
# The integrators an exported file may name: stock Mitsuba's, or the project's plugin.
INTEGRATORS = ("path", WHITTED_INTEGRATOR)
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


def _reflects(scene: Scene) -> bool:
    """Whether a path of the model follows a mirror ray (max_depth 1 stops at the first hit)."""
    return scene.has_reflection and scene.render.max_depth > 1


def stock_differences(scene: Scene) -> list[str]:
    """What stock Mitsuba's `path` computes otherwise than the model for `scene` (none: exact)."""
    out = []
    if _reflects(scene):
        out.append(
            "path adds diffuse interreflection (light bounced off one surface onto another),"
            " which the model leaves out, and samples mirrors, blends and bounces at random"
            " (noise the model has not)"
        )
    if scene.render.falloff != "inverse-square":
        out.append("point lights fall off as 1/r^2; the scene's falloff is 'none'")
    if any(scene.render.background):
        rgb = ", ".join(f"{v:g}" for v in scene.render.background)
        out.append(f"rays that miss are black; the scene's background is ({rgb})")
    return out


def exported_integrator(scene: Scene, integrator: str = "path") -> dict:
    """Stock `path` (direct light only without reflection), or `whitted_ref` without masks."""
    if integrator not in INTEGRATORS:
        raise ValueError(f"integrator must be one of {INTEGRATORS}, not {integrator!r}")
    if integrator == WHITTED_INTEGRATOR:
        return dict(whitted_dict(scene), masks=False)
    # Mitsuba's max_depth counts one more than the surfaces a path hits.
    depth = scene.render.max_depth + 1 if _reflects(scene) else STOCK_DIRECT_DEPTH
    return {"type": "path", "max_depth": depth}


def _integrator_comment(scene: Scene, integrator: str) -> str:
    if integrator == WHITTED_INTEGRATOR:
        return (
            " whitted_ref is the project's Python integrator plugin (the model exactly, RGB"
            " only: masks=false): call reference.integrator.register() before mi.load_file;"
            " the mitsuba command cannot load it "
        )
    differences = stock_differences(scene)
    if not differences:
        return (
            " stock path at max_depth 2 (direct light) computes the model exactly here: no"
            " reflection, inverse-square falloff, black background "
        )
    return (
        f" NOT the model: stock path differs from it here: {'; '.join(differences)}."
        " The integrator option of tracer export, whitted_ref, writes the project's exact one "
    )


def export_files(
    scene: Scene, path: str | os.PathLike, spp: int | None = None, integrator: str = "path"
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
    spec = scene_to_dict(
        scene, spp, integrator=exported_integrator(scene, integrator), mesh_builder=ply_shape
    )
    root = ET.Element("scene", version=XML_VERSION)
    root.append(ET.Comment(f" {scene.info.title} (exported from {scene.path.name}) "))
    root.append(ET.Comment(_integrator_comment(scene, integrator)))
    for key, value in spec.items():
        if key != "type":
            _property(root, key, value, top=True)
    ET.indent(root)
    body = ET.tostring(root, encoding="utf-8", xml_declaration=True) + b"\n"
    files[path] = with_model(body, scene_tree(scene, mesh_files))
    return files


def export_xml(
    scene: Scene,
    path: str | os.PathLike,
    spp: int | None = None,
    option: str | None = None,
    integrator: str = "path",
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
    integrator
        `path` (stock Mitsuba; `stock_differences` says where it is not the
        model) or `whitted_ref` (the project's plugin, without mask channels).

    Returns
    -------
    Path
        The XML file written.

    Examples
    --------
    >>> mi.load_file(str(export_xml(scene, "scene.xml")), optimize=False)  # doctest: +SKIP
    """
    files = export_files(scene, path, spp, integrator)
    inputs = scene_inputs(scene)
    for target in files:
        check_output(target, inputs, option)
    for target, data in files.items():  # the XML last: it names the PLY files
        write_bytes_atomic(target, data, option)
    return Path(path)
