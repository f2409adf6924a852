"""`tracer export SCENE -o scene.xml`: the scene as a Mitsuba XML file."""

from __future__ import annotations

import sys
from pathlib import Path

import tracer
from tracer.atomic import quote
from tracer.outputs import refuse_inputs, scene_inputs

from ..errors import UsageError
from ..output_file import claim_file
from ..spp_option import check_spp

# The name exported files carry in their folder's manifest.
WRITER = "tracer export -o"


def export(
    scene_path: str | Path,
    output: str | Path,
    spp: int | None = None,
    integrator: str = "path",
    parameters: dict[str, str] | None = None,
) -> Path:
    """Write the Mitsuba XML equivalent of `scene_path` (meshes as PLY files beside it).

    No file is written when any of them would replace an input or a file tracer
    did not write (`harness.output_file`), or cannot be written. With stock `path`
    where it is not the model, one warning line per difference.
    """
    if Path(output).suffix.lower() != ".xml":
        raise UsageError(f"{quote(output)}: expected a .xml output file")
    if spp is not None:
        check_spp(spp)
    refuse_inputs(output, [scene_path], "-o")
    scene = tracer.load_scene(scene_path, parameters=parameters)
    from reference.export_xml import export_files, stock_differences

    files = export_files(scene, output, spp=spp, integrator=integrator)
    inputs = scene_inputs(scene)
    outputs = {claim_file(path, "-o", WRITER, inputs): data for path, data in files.items()}
    for out, data in outputs.items():  # the XML last: it names the PLY files
        out.write_bytes(data)
    print(f"wrote {quote(output)}")
    if integrator == "path":
        for difference in stock_differences(scene):
            print(
                f"tracer: warning: {quote(output)}: stock Mitsuba 'path' is not the model here:"
                f" {difference} (--integrator whitted_ref writes the project's exact one)",
                file=sys.stderr,
            )
    return Path(output)
