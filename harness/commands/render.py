"""`tracer render SCENE -o OUT`: render one scene with either renderer."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

import tracer
from tracer.atomic import quote
from tracer.image_io import check_image_path, write_image_file
from tracer.outputs import refuse_inputs, scene_inputs

from ..errors import UsageError
from ..output_file import claim_file
from ..progress import Progress

RENDERERS = ("tracer", "mitsuba")
# The name images carry in their folder's manifest.
WRITER = "tracer render -o"


def render_scene(
    scene_path: str | Path,
    output: str | Path,
    renderer: str = "tracer",
    spp: int | None = None,
    seed: int = 0,
    threads: int | None = None,
    variant: str | None = None,
    allow_outside: bool = False,
    adaptive: bool = False,
    numerics: str = "robust",
    explain: bool = False,
    timeout: float | None = None,
    parameters: dict[str, str] | None = None,
) -> Path:
    """Render `scene_path` into `output` (.png, .exr or .npy); returns the output path.
    `parameters` give an XML scene's ``$name`` values (``-D``).

    Nothing is written unless the render completes (the file is renamed into place);
    an output that is one of the run's inputs, a file tracer did not write
    (`harness.output_file`), or cannot be written, is refused first.
    Past `timeout` seconds of rendering, `tracer.render.RenderTimeout` is raised.
    """
    if timeout is not None and not (math.isfinite(timeout) and timeout > 0):
        raise UsageError(f"--timeout: expected a positive number of seconds, got {timeout:g}")
    try:
        out = check_image_path(output)
    except ValueError as err:
        raise UsageError(str(err)) from None
    if renderer not in RENDERERS:
        raise UsageError(f"--renderer: expected one of {', '.join(RENDERERS)}, got '{renderer}'")
    refuse_inputs(out, [scene_path], "-o")
    scene = tracer.load_scene(scene_path, allow_outside=allow_outside, parameters=parameters)
    if numerics not in tracer.NUMERICS:
        raise UsageError(f"--numerics: expected one of {', '.join(tracer.NUMERICS)}")
    if renderer == "mitsuba":
        from reference.render import check_readable

        check_readable(scene, variant)  # a file Mitsuba refuses: exit 2, nothing claimed
    target = claim_file(out, "-o", WRITER, scene_inputs(scene))  # before the render
    cam = scene.camera
    print(f"rendering {quote(scene_path)} ({cam.width}x{cam.height}, {renderer})", flush=True)
    if explain and renderer == "tracer":
        for line in tracer.explain(
            tracer.make_plan(scene, numerics=numerics), adaptive, numerics, threads
        ):
            print(f"  {line}")
    if renderer == "tracer":
        try:
            result = tracer.render(
                scene,
                spp=spp,
                seed=seed,
                threads=threads,
                progress=Progress("render"),
                adaptive=adaptive,
                numerics=numerics,
                timeout=timeout,
            )
        except ValueError as err:
            raise UsageError(str(err)) from None
        image, seconds = result.image, result.seconds
        if explain:
            print(f"  traced {result.mean_spp:.1f} samples per pixel, {result.rays} rays in all")
            if adaptive:
                print(f"  pixels: {_decision_shares(result)}")
    else:
        from reference import render_reference

        ref = render_reference(scene, spp=spp, seed=seed, variant=variant, timeout=timeout)
        image, seconds = ref.image, ref.seconds
    target.write_with(lambda tmp: write_image_file(image, tmp, out.suffix))
    h, w = image.shape[:2]
    print(f"wrote {quote(out)} ({w}x{h}, {renderer}, {seconds:.3f} s)")
    return out


def _decision_shares(result: tracer.RenderResult) -> str:
    """'kept 81.5%, verified 9.2%, ...': how the adaptive mode settled the pixels."""
    counts = np.bincount(result.decision.ravel(), minlength=len(tracer.DECISIONS))
    shares = counts / max(1, result.decision.size)
    return ", ".join(
        f"{name} {share:.1%}" for name, share in zip(tracer.DECISIONS, shares, strict=True) if share
    )
