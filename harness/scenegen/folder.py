"""The output folder of a generated population and its index, `scenes.json`.

The folder is an output folder of the tool (`harness.output_dir`): accepted
when new, empty, or holding only files tracer commands wrote there, as its
`.tracer-manifest.json` records them; anything else (a file of others, a
scene edited since) is refused with one line naming --out. Every scene is
generated into a staging folder first and the whole population installed at
the end, `scenes.json` last, so an interrupted run leaves the folder as it was.
"""

from __future__ import annotations

import json
from pathlib import Path

from ..output_dir import OutputFolder, claim_folder

MANIFEST = "scenes.json"
GENERATOR = "harness.scenegen"
MANIFEST_VERSION = 1
# Every file the generator writes besides the manifest starts so (scene.scene_name).
SCENE_PREFIX = "scene-"
# The name its files carry in the folder's .tracer-manifest.json.
WRITER = "python -m harness.scenegen --out"


def claim(out: Path) -> OutputFolder:
    """`out` claimed as the population's folder (created when absent); UsageError if not ours."""
    return claim_folder(out, "--out")


def manifest_bytes(manifest: dict) -> bytes:
    """The bytes of `scenes.json`: the generator's name and version, then `manifest`."""
    body = {"generator": GENERATOR, "version": MANIFEST_VERSION, **manifest}
    return (json.dumps(body, indent=1) + "\n").encode()
