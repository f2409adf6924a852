"""Mitsuba's configurations in `tracer bench`: its samplers at each spp and its stock `path`.

At one spp, each sampler that takes that spp renders with the Whitted integrator
(`render_reference`): `independent` at any spp, `stratified` and `multijitter`
only at a perfect square. Where the scene has no reflection and its lights fall
off with the inverse square, Mitsuba's stock `path` integrator at max_depth 2
renders the same image natively, so it is timed too.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import mitsuba as mi
import numpy as np

from reference.convert import scene_to_dict
from reference.render import render_reference
from tracer.scene import Scene

SAMPLERS = ("independent", "stratified", "multijitter")
# The seed of every bench render.
BENCH_SEED = 1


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


def mitsuba_renders(scene: Scene, spp: int) -> dict[str, Callable[[], object]]:
    """Every Mitsuba configuration of the bench at `spp`, by its name in the bench record:
    ``mitsuba-<sampler>`` and ``mitsuba-path``."""
    renders: dict[str, Callable[[], object]] = {}
    for sampler in SAMPLERS:
        if sampler == "independent" or math.isqrt(spp) ** 2 == spp:
            renders[f"mitsuba-{sampler}"] = lambda s=sampler: render_reference(
                scene, spp=spp, seed=BENCH_SEED, sampler=s
            )
    if not scene.has_reflection and scene.render.falloff == "inverse-square":
        renders["mitsuba-path"] = stock_path_render(scene, spp)
    return renders
