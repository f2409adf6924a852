"""`render`: the image and per-pixel masks of a scene, from the C++ core."""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Collection, Iterable
from dataclasses import dataclass

import numpy as np

from . import _core, limits
from .core_scene import build_core_scene
from .scene import Scene

# How often the waiting Python thread wakes to report progress and to notice
# Ctrl-C; well under DESIGN's 2 s stop bound.
_POLL_SECONDS = 0.05
# Seeds travel to the core as doubles: integers up to 2^53 are exact.
MAX_SEED = 2**53 - 1
# RenderResult.decision's codes (render.h PixelDecision): the full spp of a plain
# render; the pilot's quadrature, kept outright or after verification; the
# verify samples' mean over a soft edge; the full spp after the pilot.
DECISIONS: tuple[str, ...] = tuple(_core.DECISIONS)  # render.h kDecisionNames


class RenderTimeout(TimeoutError):
    """A render ran past its wall-clock budget and was cancelled (nothing was kept)."""

    def __init__(self, budget: float) -> None:
        super().__init__(f"the render ran past its time budget of {budget:g} s")
        self.budget = budget


@dataclass(frozen=True, eq=False)
class RenderResult:
    """An image and what each pixel saw.

    Attributes
    ----------
    image : float32 (H, W, 3), linear sRGB radiance.
    object : int32 (H, W), the scene object hit by the pixel's central sample, -1 on a miss.
    kinds : uint8 (H, W), bit `KIND_CODE[k]` where any sample first hit a primitive of kind k.
    shadowed : uint32 (H, W), bit i where light i was occluded at any sample's first hit.
    reflected : bool (H, W), where any sample took a reflected ray.
    samples : int32 (H, W), samples traced per pixel: spp; where adaptive, the pilot's
        (the centre and the 1 to 4 corners the pixel owns), plus spp where refined.
    rays : total rays traced (camera, shadow and reflected).
    decision : uint8 (H, W), how the adaptive mode settled each pixel, an index
        into `DECISIONS`; all "full" in a plain render.
    """

    image: np.ndarray
    object: np.ndarray
    kinds: np.ndarray
    shadowed: np.ndarray
    reflected: np.ndarray
    samples: np.ndarray
    rays: int
    spp: int
    seed: int
    seconds: float
    faults: tuple[str, ...] = ()
    adaptive: bool = False
    decision: np.ndarray | None = None

    @property
    def mean_spp(self) -> float:
        """Samples actually traced per pixel, on average."""
        return float(self.samples.mean())


def _check_arguments(scene: Scene, spp: int | None, seed: int, threads: int | None) -> int:
    spp = scene.render.spp if spp is None else spp
    if not isinstance(spp, int) or not 1 <= spp <= limits.MAX_SPP or math.isqrt(spp) ** 2 != spp:
        raise ValueError(f"spp must be a perfect square in [1, {limits.MAX_SPP}], got {spp!r}")
    if not isinstance(seed, int) or not 0 <= seed <= MAX_SEED:
        raise ValueError(f"seed must be an integer in [0, {MAX_SEED}], got {seed!r}")
    if threads is not None and (not isinstance(threads, int) or not 1 <= threads <= 1024):
        raise ValueError(f"threads must be an integer in [1, 1024], got {threads!r}")
    return spp


def render(
    scene: Scene,
    spp: int | None = None,
    threads: int | None = None,
    seed: int = 0,
    faults: Iterable[str] = (),
    progress: Callable[[float], None] | None = None,
    numerics: str = "robust",
    adaptive: bool = False,
    specialise: bool | Collection[str] = True,
    dispatch: str = "kind",
    timeout: float | None = None,
    integrator: str = "lanes",
) -> RenderResult:
    """Render `scene` with the tracer.

    Parameters
    ----------
    spp : samples per pixel, a perfect square; default the scene's.
    threads : worker threads; default all cores. The image does not depend on it.
    seed : changes the jitter; the same seed gives the same bytes.
    faults : planted faults (`tracer.faults.FAULTS`), a testing aid only.
    progress : called with the finished fraction while the render runs.
    numerics : "robust" (default) or a textbook mode of `tracer.numerics`, for comparisons.
    adaptive : trace a pilot at every pixel corner and centre, keep its quadrature
        where the pixel and its neighbours saw one surface and light set, and the
        full spp only elsewhere (edges, shadow boundaries, steep gradients).
    specialise : drop work the scene cannot need (`tracer.plan`): True, False, or the
        names allowed (`tracer.plan.SPECIALISATIONS`); less only to measure it.
    dispatch : "kind" (default) or "virtual": intersection through virtual calls on
        one object per primitive, the same image, only to measure what it costs.
    timeout : wall-clock budget in seconds; past it the render is cancelled (within
        one pixel, as for an interruption) and `RenderTimeout` is raised.
    integrator : "lanes" (default), or "path": each camera ray alone through the
        model's statement (tracer/src/trace_path.cpp), no grids, no specialisation;
        the same bytes, slower, to check the renderer against its specification.

    A KeyboardInterrupt (or any exception raised in the waiting thread, such as a
    signal handler's) stops the workers within one pixel and is re-raised.

    Examples
    --------
    >>> result = render(load_scene("scenes/sphere-one-light.toml"), spp=4)  # doctest: +SKIP
    >>> result.image.shape
    (240, 320, 3)
    """
    spp = _check_arguments(scene, spp, seed, threads)
    if timeout is not None and not timeout > 0:
        raise ValueError(f"timeout must be a positive number of seconds, got {timeout!r}")
    faults = tuple(faults)
    core = build_core_scene(
        scene,
        spp=spp,
        seed=seed,
        faults=faults,
        numerics=numerics,
        adaptive=adaptive,
        specialise=specialise,
        dispatch=dispatch,
        integrator=integrator,
    )
    job = _core.RenderJob(core, threads or 0)
    start = time.perf_counter()
    deadline = math.inf if timeout is None else start + timeout
    job.start()
    try:
        while not job.wait(_POLL_SECONDS):
            if time.perf_counter() > deadline:
                raise RenderTimeout(timeout)
            if progress:
                progress(job.progress())
    except BaseException:
        job.cancel()
        job.wait(math.inf)
        raise
    seconds = time.perf_counter() - start
    if progress:
        progress(1.0)
    image, obj, kinds, shadowed, reflected, samples, rays, decision = job.outputs()
    return RenderResult(
        image,
        obj,
        kinds,
        shadowed,
        reflected.astype(bool),
        samples,
        int(rays.sum()),
        spp,
        seed,
        seconds,
        faults,
        adaptive,
        decision,
    )
