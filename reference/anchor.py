"""The bench's anchor: Mitsuba at its best for the image the tracer computes.

The image of `render_reference` without what only conformance needs: the plain
integrator ``whitted_plain`` (`reference.plain_integrator`: no mask AOVs), in
the llvm variant, the scene loaded with Mitsuba's default optimisation
(`optimize=True`: meshes sharing a BSDF merged, since no shape id is needed to
name a kind). The passes, their seeds and their sample counts are those of
`render_reference`, so at equal spp, seed and sampler both estimate the same
pixels from the same samples. The JIT compile time is reported apart
(`compile_seconds`): it is paid by the first render of a scene shape and hit
in Dr.Jit's kernel cache after.

A Mitsuba XML scene is rendered from the model (`reference.convert`), not from
its file, so the anchor times the same conversion on every scene.
"""

from __future__ import annotations

from dataclasses import dataclass

import mitsuba as mi
import numpy as np

from reference.convert import scene_to_dict
from reference.plain_integrator import register
from reference.render import pass_spp, run_passes
from reference.variant import PREFERRED_VARIANT, choose_variant
from tracer.scene import Scene


@dataclass(frozen=True, eq=False)
class AnchorRender:
    """A Mitsuba image of `scene` and what it cost.

    Attributes
    ----------
    image : float32 (H, W, 3) linear sRGB.
    spp : samples per pixel in all, in `passes` passes.
    seconds : wall time of the render passes (not the scene conversion).
    compile_seconds : JIT code generation and compile time within `seconds`.
    """

    image: np.ndarray
    spp: int
    passes: int
    seconds: float
    compile_seconds: float | None


def plain_integrator_dict(scene: Scene) -> dict:
    """Parameters of ``whitted_plain`` for `scene`."""
    return {
        "type": register(),
        "max_depth": int(scene.render.max_depth),
        "falloff": scene.render.falloff,
        "background": ",".join(repr(float(v)) for v in scene.render.background),
    }


def render_anchor(
    scene: Scene, spp: int, seed: int = 0, sampler: str = "stratified"
) -> AnchorRender:
    """Render `scene` with the plain Whitted integrator in llvm: the image only.

    Raises
    ------
    reference.ReferenceUnavailable
        llvm_ad_rgb does not work here (the anchor has no scalar fallback).

    Examples
    --------
    >>> render_anchor(scene, spp=16).image.shape  # doctest: +SKIP
    (240, 320, 3)
    """
    choose_variant(PREFERRED_VARIANT)
    per_pass = pass_spp(spp, scene.camera.width * scene.camera.height, sampler)
    spec = scene_to_dict(scene, per_pass, seed, sampler, integrator=plain_integrator_dict(scene))
    mi_scene = mi.load_dict(spec)  # optimize=True: Mitsuba's default
    timed = run_passes(mi_scene, seed, spp, per_pass)
    return AnchorRender(
        image=timed["mean"][..., :3].astype(np.float32),
        spp=spp,
        passes=spp // per_pass,
        seconds=timed["seconds"],
        compile_seconds=timed["compile"],
    )
