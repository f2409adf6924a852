"""Mitsuba's configurations in `tracer bench`: the anchor with its samplers, its stock
`path`, and apart the AOV integrator.

The anchor is Mitsuba at its best for the tracer's image (`render_anchor`: the
plain Whitted integrator without mask AOVs, in llvm, the scene loaded
optimised). At one spp, each sampler that takes that spp renders with it:
`independent` at any spp, `stratified` and `multijitter` only at a perfect
square. Where the scene has no reflection and its lights fall off with the
inverse square, Mitsuba's stock `path` integrator at max_depth 2 renders the
same image natively, so it is timed too. The project's conformance integrator
(`render_reference`, which also computes the masks) is timed at a square spp,
stratified, under a name of its own, ``mitsuba-aov-stratified``
(`harness.bench_renderers`), shown apart from the anchor.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import mitsuba as mi
import numpy as np

from reference.anchor import render_anchor
from reference.convert import scene_to_dict
from reference.render import render_reference
from tracer.scene import Scene

SAMPLERS = ("independent", "stratified", "multijitter")
# The seed of every bench render.
BENCH_SEED = 1
# The AOV integrator's name in the bench record (`harness.bench_renderers.AOV_RENDERER`).
AOV_NAME = "mitsuba-aov-stratified"


def stock_path_render(scene: Scene, spp: int) -> Callable[[], np.ndarray]:
    """Mitsuba's stock `path` integrator at max_depth 2: the same image, natively.

    The scene is loaded now; each call of the returned function renders it (RGB).
    """
    mi_scene = mi.load_dict(
        scene_to_dict(
            scene, spp, BENCH_SEED, "stratified", integrator={"type": "path", "max_depth": 2}
        )
    )

    def render() -> np.ndarray:
        image = np.asarray(mi.render(mi_scene, spp=spp, seed=BENCH_SEED), dtype=np.float32)
        return image[..., :3]

    return render


def anchor_render(scene: Scene, spp: int, sampler: str) -> Callable[[], object]:
    """The anchor at `spp` with `sampler`: each call renders `scene` (`AnchorRender`)."""
    return lambda: render_anchor(scene, spp, BENCH_SEED, sampler)


def aov_render(scene: Scene, spp: int, sampler: str = "stratified") -> Callable[[], object]:
    """The conformance integrator, masks and all: each call renders `scene`
    (`ReferenceRender`)."""
    return lambda: render_reference(scene, spp, BENCH_SEED, sampler)


def mitsuba_renders(scene: Scene, spp: int) -> dict[str, Callable[[], object]]:
    """Every Mitsuba configuration of the bench at `spp`, by its name in the bench record:
    the anchor's ``mitsuba-<sampler>`` and ``mitsuba-path``, then ``mitsuba-aov-stratified``."""
    square = math.isqrt(spp) ** 2 == spp
    renders: dict[str, Callable[[], object]] = {}
    for sampler in SAMPLERS:
        if sampler == "independent" or square:
            renders[f"mitsuba-{sampler}"] = anchor_render(scene, spp, sampler)
    if not scene.has_reflection and scene.render.falloff == "inverse-square":
        renders["mitsuba-path"] = stock_path_render(scene, spp)
    if square:
        renders[AOV_NAME] = aov_render(scene, spp)
    return renders
