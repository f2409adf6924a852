"""`tracer export SCENE -o scene.xml`: the scene as a Mitsuba XML file."""

from __future__ import annotations

from pathlib import Path

import tracer
from tracer.atomic import quote
from tracer.outputs import refuse_inputs

from ..errors import UsageError
from ..spp_option import check_spp


def export(scene_path: str | Path, output: str | Path, spp: int | None = None) -> Path:
    """Write the Mitsuba XML equivalent of `scene_path` (meshes as PLY files beside it).

    No file is written when any of them would replace an input or cannot be written.
    """
    if Path(output).suffix.lower() != ".xml":
        raise UsageError(f"{quote(output)}: expected a .xml output file")
    if spp is not None:
        check_spp(spp)
    refuse_inputs(output, [scene_path], "-o")
    scene = tracer.load_scene(scene_path)
    from reference import export_xml

    path = export_xml(scene, output, spp=spp, option="-o")
    print(f"wrote {path}")
    return path
