"""Render a scene with Mitsuba and the Whitted integrator: image plus per-pixel masks.

Samples are rendered in passes of at most `MAX_PASS_SPP` (and at most
`MAX_PASS_SAMPLES` samples in all), each with its own seed, and averaged: the
box filter weighs every sample alike, so the mean of equal passes is the
estimate at the full sample count.

A pass is one JIT kernel launch that nothing can interrupt, and on a slow
machine it takes seconds. So the passes run on a worker thread (Dr.Jit releases
the GIL while a kernel runs) and the calling thread waits in short slices: a
Ctrl-C reaches it at once and is re-raised there, and the worker stops before
its next pass. The pass under way is abandoned, not waited for; a process that
exits while one runs must leave with `os._exit` (`pass_in_flight` says when),
since tearing Dr.Jit down under a running kernel crashes.

A time budget (`timeout`, or `time_budget` around callers such as the cache)
stops the passes the same way, but waits for the pass under way to end before
raising `RenderTimeout`: the process goes on (the next scene of a suite), and a
second render must not start beside an abandoned kernel.
"""

from __future__ import annotations

import math
import re
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass

import drjit as dr
import mitsuba as mi
import numpy as np

from reference.convert import load_scene_dict, scene_to_dict
from reference.file_scene import file_scene, sampler_kind
from reference.integrator import mask_channel_names, register
from reference.key import is_file_scene
from reference.variant import choose_variant
from tracer.errors import SceneError
from tracer.render import RenderTimeout
from tracer.scene import KIND_CODE, PRIMITIVE_KINDS, Scene

# Most samples per pixel in one pass: a pass is one JIT kernel launch, and
# 256 = 16 x 16 strata keeps stratification useful.
MAX_PASS_SPP = 256
# Most samples (pixels x spp) in one pass: bounds the wavefront's memory (~2 GB).
MAX_PASS_SAMPLES = 1 << 24
# Seeds of passes after the first: a large odd stride (2^32 / golden ratio), so
# the passes of seed s never reuse the seeds of small neighbouring s.
SEED_STRIDE = 0x9E3779B9
# A mask channel is "set" where any sample of the pixel set it: its mean > 0.
MASK_THRESHOLD = 0.0
# How often the waiting thread wakes to let a pending Ctrl-C through (seconds).
_WAIT_SLICE = 0.05
# One event per worker whose passes still run (abandoned or not), set when they end.
_in_flight: set[threading.Event] = set()
# The budget that `time_budget` sets: (deadline on time.monotonic(), budget in seconds).
_budget: ContextVar[tuple[float, float] | None] = ContextVar("reference_budget", default=None)
# The callback `pass_progress` installs: told the fraction of passes done after each.
_progress: ContextVar[Callable[[float], None] | None] = ContextVar(
    "reference_progress", default=None
)


@dataclass(frozen=True, eq=False)
class ReferenceRender:
    """A Mitsuba reference image and the tracer-compatible per-pixel masks.

    Attributes
    ----------
    image : float32 (H, W, 3) linear sRGB.
    kinds : uint8 (H, W), bit `KIND_CODE[k]` where kind k was hit first.
    shadowed : uint32 (H, W), bit i where light i is occluded at the first hit.
    reflected : bool (H, W), where a sample followed a reflected ray.
    variant, mitsuba_version : what rendered it.
    spp : samples per pixel in all; `passes` of spp / passes each.
    seconds : wall time of the render passes (not the scene conversion).
    compile_seconds : JIT code generation and compile time within `seconds`, or
        None where the variant does not report it.
    from_cache : True when `reference.cache` read it back from disk.
    """

    image: np.ndarray
    kinds: np.ndarray
    shadowed: np.ndarray
    reflected: np.ndarray
    variant: str
    mitsuba_version: str
    spp: int
    passes: int
    seconds: float
    compile_seconds: float | None
    from_cache: bool = False


# Samplers whose sample count Mitsuba rounds up to a grid of strata.
SQUARE_SAMPLERS = ("stratified", "multijitter")


def pass_spp(spp: int, pixels: int, sampler: str = "stratified") -> int:
    """Samples per pixel of each pass: the largest divisor of `spp` within the limits.

    For `stratified` and `multijitter` it is also a perfect square (Mitsuba
    rounds other counts up, so a pass would take more samples than it says).

    Examples
    --------
    >>> pass_spp(1024, 160 * 120)
    256
    >>> pass_spp(1024, 320 * 240)  # 256 would pass MAX_PASS_SAMPLES
    64
    >>> pass_spp(8, 100)
    4
    """
    limit = max(1, min(spp, MAX_PASS_SPP, MAX_PASS_SAMPLES // max(pixels, 1)))
    for q in range(limit, 0, -1):
        square = math.isqrt(q) ** 2 == q
        if spp % q == 0 and (square or sampler not in SQUARE_SAMPLERS):
            return q
    return 1


def pass_seed(seed: int, index: int) -> int:
    """Seed of pass `index`; pass 0 uses `seed` itself."""
    return (seed + index * SEED_STRIDE) % (1 << 32)


def _compile_seconds(history: list[dict]) -> float | None:
    times = [h.get("codegen_time", 0.0) + h.get("backend_time", 0.0) for h in history]
    return sum(times) / 1000.0 if history else None


def pass_in_flight() -> bool:
    """Whether a Mitsuba pass is still running on a worker thread."""
    return any(not done.is_set() for done in _in_flight)


def _passes(
    mi_scene, seed: int, count: int, per_pass: int, stop: threading.Event, progress=None
) -> np.ndarray:
    total = None
    for index in range(count):
        if stop.is_set():
            raise KeyboardInterrupt
        image = mi.render(mi_scene, spp=per_pass, seed=pass_seed(seed, index))
        array = np.array(image, dtype=np.float64)
        total = array if total is None else total + array
        if progress is not None:
            progress((index + 1) / count)
    return total / count


def _timed_passes(
    mi_scene, seed: int, count: int, per_pass: int, stop: threading.Event, progress=None
) -> dict:
    """Mean of the passes, wall time, JIT compile time (Dr.Jit flags are per thread)."""
    jit = dr.is_jit_v(mi.Float)
    if jit:
        dr.kernel_history()  # reading the history empties it
        dr.set_flag(dr.JitFlag.KernelHistory, True)
    start = time.perf_counter()
    try:
        mean = _passes(mi_scene, seed, count, per_pass, stop, progress)
    finally:
        seconds = time.perf_counter() - start
        history = dr.kernel_history() if jit else []
        if jit:
            dr.set_flag(dr.JitFlag.KernelHistory, False)
    return {"mean": mean, "seconds": seconds, "compile": _compile_seconds(history) if jit else None}


@contextmanager
def time_budget(seconds: float | None) -> Iterator[None]:
    """Reference renders inside the block stop with `RenderTimeout` `seconds` from now."""
    token = _budget.set(None if seconds is None else (time.monotonic() + seconds, seconds))
    try:
        yield
    finally:
        _budget.reset(token)


def _deadline(timeout: float | None) -> tuple[float, float] | None:
    """The sooner of `timeout` from now and the enclosing `time_budget`'s deadline."""
    outer = _budget.get()
    own = None if timeout is None else (time.monotonic() + timeout, timeout)
    return min((b for b in (outer, own) if b is not None), default=None)


def _on_worker(
    work: Callable[[threading.Event], dict], deadline: tuple[float, float] | None = None
) -> dict:
    """Run `work(stop)` on a daemon thread; wait for it where a Ctrl-C can land.

    Past `deadline` (monotonic time, budget) the worker is told to stop, its pass
    under way is waited for, and `RenderTimeout` is raised.
    """
    stop, done, outcome = threading.Event(), threading.Event(), {}

    def body() -> None:
        try:
            outcome["value"] = work(stop)
        except BaseException as err:  # handed to the waiting thread
            outcome["error"] = err
        finally:
            done.set()
            _in_flight.discard(done)

    # (Not Thread.join: in Python 3.11 a Ctrl-C during join can leave is_alive() False.)
    _in_flight.add(done)
    threading.Thread(target=body, name="mitsuba-passes", daemon=True).start()
    try:
        while not done.wait(_WAIT_SLICE):
            if deadline is not None and time.monotonic() > deadline[0]:
                stop.set()
                while not done.wait(_WAIT_SLICE):
                    pass
                raise RenderTimeout(deadline[1])
    except BaseException:
        stop.set()
        raise
    if "error" in outcome:
        raise outcome["error"]
    return outcome["value"]


def run_passes(
    mi_scene, seed: int, spp: int, per_pass: int, deadline: tuple[float, float] | None = None
) -> dict:
    """Render `spp` samples in passes of `per_pass` on a worker thread (see the module).

    Returns the mean of the passes ("mean", float64 channels), their wall time
    ("seconds") and the JIT compile time within it ("compile", None off JIT).
    """
    progress = _progress.get()  # read here: the worker thread has a context of its own
    count = spp // per_pass
    return _on_worker(
        lambda stop: _timed_passes(mi_scene, seed, count, per_pass, stop, progress), deadline
    )


@contextmanager
def pass_progress(callback: Callable[[float], None] | None) -> Iterator[None]:
    """Reference renders inside the block call `callback(fraction done)` after each pass."""
    token = _progress.set(callback)
    try:
        yield
    finally:
        _progress.reset(token)


def _masks(channels: np.ndarray, light_count: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    kinds = np.zeros(channels.shape[:2], dtype=np.uint8)
    for name in PRIMITIVE_KINDS:
        hit = channels[..., KIND_CODE[name]] > MASK_THRESHOLD
        kinds |= hit.astype(np.uint8) << KIND_CODE[name]
    shadowed = np.zeros(channels.shape[:2], dtype=np.uint32)
    for i in range(light_count):
        hit = channels[..., len(PRIMITIVE_KINDS) + i] > MASK_THRESHOLD
        shadowed |= hit.astype(np.uint32) << np.uint32(i)
    return kinds, shadowed, channels[..., -1] > MASK_THRESHOLD


def _mitsuba_scene(scene: Scene, spp: int, seed: int, sampler: str) -> tuple[object, int]:
    """The Mitsuba scene to render and its samples per pass: a scene read from a Mitsuba
    XML file is that file as Mitsuba reads it (`reference.file_scene`), with its own
    sampler kind; any other is the model converted (`reference.convert`)."""
    pixels = scene.camera.width * scene.camera.height
    if is_file_scene(scene):
        mi_scene = _read_file_scene(scene)
        return mi_scene, pass_spp(spp, pixels, sampler_kind(mi_scene))
    per_pass = pass_spp(spp, pixels, sampler)
    return load_scene_dict(scene_to_dict(scene, per_pass, seed, sampler)), per_pass


def _mitsuba_message(err: Exception) -> str:
    """Mitsuba's error on one line, without its source location ("[parser.cpp:444] ")."""
    text = " ".join(str(err).split())
    return re.sub(r"^\[[\w.]+:\d+\]\s*", "", text)


def _read_file_scene(scene: Scene):
    """`file_scene(scene)`; Mitsuba refusing the file is the user's input: `SceneError`."""
    try:
        return file_scene(scene)
    except SceneError:
        raise
    except RuntimeError as err:
        message = f"Mitsuba cannot read it: {_mitsuba_message(err)}"
        raise SceneError(scene.path, "", message) from None


def check_readable(scene: Scene, variant: str | None = None) -> None:
    """Raise `SceneError` naming the file when Mitsuba cannot read a scene that was
    read from an XML file (a property our reader does not use, say); nothing renders.
    Any other scene is converted from the model and always reads."""
    if not is_file_scene(scene):
        return
    choose_variant(variant)
    register()
    _read_file_scene(scene)


def render_reference(
    scene: Scene,
    spp: int | None = None,
    seed: int = 0,
    sampler: str = "stratified",
    variant: str | None = None,
    timeout: float | None = None,
) -> ReferenceRender:
    """Render `scene` with Mitsuba's Whitted integrator; image and masks.

    A scene read from a Mitsuba XML file is rendered from that file, as Mitsuba
    reads it (`reference.file_scene`; `sampler` is then the file's own).

    Parameters
    ----------
    scene
        The validated scene model.
    spp
        Samples per pixel; default `scene.render.spp`.
    seed
        Sampler seed; the image is a pure function of it.
    sampler
        `stratified`, `independent` or `multijitter`.
    variant
        A Mitsuba variant; default `choose_variant()`'s choice.
    timeout
        Wall-clock budget in seconds (with any enclosing `time_budget`, the sooner):
        past it the passes stop and `RenderTimeout` is raised.

    Examples
    --------
    >>> ref = render_reference(scene, spp=16)  # doctest: +SKIP
    >>> ref.image.shape == (scene.camera.height, scene.camera.width, 3)  # doctest: +SKIP
    True
    """
    deadline = _deadline(timeout)
    variant = choose_variant(variant)
    register()
    spp = int(spp or scene.render.spp)
    mi_scene, per_pass = _mitsuba_scene(scene, spp, seed, sampler)
    timed = run_passes(mi_scene, seed, spp, per_pass, deadline)
    mean = timed["mean"]
    masks = len(mask_channel_names(len(scene.lights)))
    colour = mean.shape[-1] - masks
    if colour not in (3, 4):  # RGB, or RGBA from a film with an alpha channel
        raise RuntimeError(f"expected RGB and {masks} mask channels, got {mean.shape[-1]}")
    channels = mean[..., colour:]
    kinds, shadowed, reflected = _masks(channels, len(scene.lights))
    return ReferenceRender(
        image=mean[..., :3].astype(np.float32),
        kinds=kinds,
        shadowed=shadowed,
        reflected=reflected,
        variant=variant,
        mitsuba_version=mi.__version__,
        spp=spp,
        passes=spp // per_pass,
        seconds=timed["seconds"],
        compile_seconds=timed["compile"],
    )
