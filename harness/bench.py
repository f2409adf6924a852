"""Speed against error: the tracer beside Mitsuba on the benchmark scenes.

For each scene: a converged Mitsuba reference (cached); then the tracer at each
spp (plain and adaptive) and Mitsuba at the same spp. Mitsuba's side is its best
for the same image, the anchor (`reference.anchor`): the plain Whitted
integrator without mask AOVs, in llvm, the scene loaded optimised, with its
independent, stratified and multijitter samplers (and its stock `path`
integrator where the scene has no reflection). The project's conformance
integrator, which also computes the masks (AOVs), is timed beside it, labelled
`mitsuba-aov-stratified` and kept out of the anchor's figures
(`harness.bench_renderers`). Every run is timed warm (median of `REPEATS`
rounds after a warm-up, more runs per round for the cheapest and more rounds
where rounds are short; Mitsuba's JIT compilation, paid in the warm-up, is
reported apart) and compared with the reference (Delta E mean / p99, SSIM).
From the curves: the throughput at equal spp, and the speed-up at equal error,
where the time each configuration needs to reach a target Delta E is
interpolated on its log-log curve.

This file holds what is run; how it is timed is `harness.bench_timing`, what the
runs say `harness.bench_analysis`, and what is recorded `harness.bench_records`.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

import tracer
from tracer.plan import SPECIALISATIONS

from .bench_records import REFERENCE_SPP, Run, SceneBench
from .bench_renderers import RENDERERS
from .bench_timing import (
    CHEAP_ROUND_SECONDS,
    CURVE_SPAN_SECONDS,
    MAX_ROUNDS,
    Timed,
    interleaved,
    median_seconds,
)
from .metrics import compare_images
from .progress import Progress
from .suite import suite_dir

SPPS = (1, 4, 16, 64, 256)
# The configurations of the curves in the order of the record's runs: the tracer's,
# then Mitsuba's (`reference.mitsuba_renders`: the anchor with its samplers, its stock
# `path`, then the AOV integrator).
RUN_ORDER = tuple(RENDERERS)
# spp of the whole-process, thread-scaling and dispatch runs.
PROCESS_SPP = 16
# Suite scenes (`harness.suite`) on which a specialisation applies (`tracer.plan`),
# each timed with every specialisation on and with all but that one: the lone objects that need no
# shadow rays, a convex mesh whose own shadow rays skip its BVH, and direction
# grids on the bench scene without reflection (camera and shadow rays, the only
# rays they serve, are all its rays).
SPECIALISATION_SCENES = {
    "no shadow rays (lone sphere)": ("sphere-one-light.toml", "no-shadow-rays"),
    "no shadow rays (lone plane)": ("plane-floor.toml", "no-shadow-rays"),
    "no shadow rays (lone infinite cylinder)": ("cylinder-y.toml", "no-shadow-rays"),
    "shadow rays off a convex mesh skip it (icosphere)": (
        "mesh-icosphere.toml",
        "mesh-behind-facets",
    ),
    "direction grids (two lights, five primitives)": (
        "bench/two-lights-five-prims.toml",
        "direction-grids",
    ),
}
SPECIALISATION_SPP = 256


def _errors(image: np.ndarray, reference: np.ndarray) -> tuple[float, float, float]:
    m = compare_images(image, reference).metrics()
    return m.delta_e_mean, m.delta_e_p99, m.ssim


def _renders_at(scene: tracer.Scene, spp: int) -> dict[str, Callable[[], object]]:
    """Every configuration of the curves at one spp, by renderer name (`RUN_ORDER`)."""
    from reference import mitsuba_renders

    renders: dict[str, Callable[[], object]] = {
        "tracer": lambda: tracer.render(scene, spp=spp),
        "tracer-adaptive": lambda: tracer.render(scene, spp=spp, adaptive=True),
    }
    return renders | mitsuba_renders(scene, spp)


def _run(name: str, spp: int, timed: Timed, reference: np.ndarray, pixels: int) -> Run:
    result = timed.result
    image = result if isinstance(result, np.ndarray) else result.image
    de, p99, ssim = _errors(image, reference)
    # A tracer result says what it traced; Mitsuba's renders trace exactly spp.
    return Run(
        name,
        spp,
        getattr(result, "mean_spp", spp),
        median_seconds(timed),
        tuple(timed.times),
        getattr(timed.warmup, "compile_seconds", None),
        de,
        p99,
        ssim,
        getattr(result, "rays", None),
        pixels,
    )


def curve_runs(scene: tracer.Scene, reference: np.ndarray, spps: Sequence[int]) -> list[Run]:
    """The tracer's and Mitsuba's time-against-error curves, each spp's configurations
    timed in turns (`interleaved`), so a slow spell of the machine falls on both
    renderers alike instead of on whichever ran during it."""
    pixels = scene.camera.width * scene.camera.height
    runs = []
    for spp in spps:
        renders = _renders_at(scene, spp)
        timings = interleaved(
            renders,
            round_seconds=CHEAP_ROUND_SECONDS,
            span_seconds=CURVE_SPAN_SECONDS,
            max_repeats=MAX_ROUNDS,
        )
        for name, timed in timings.items():
            runs.append(_run(name, spp, timed, reference, pixels))
    return sorted(runs, key=lambda r: (RUN_ORDER.index(r.renderer), r.spp))


def dispatch_seconds(scene: tracer.Scene, spp: int = PROCESS_SPP) -> dict[str, float]:
    """The tutorial's claim: dispatch by kind against virtual calls, same image and
    the same rays tested against the same primitives: without specialisations, so
    that neither has direction grids (virtual dispatch never does)."""
    runs = interleaved(
        {
            d: lambda d=d: tracer.render(scene, spp=spp, dispatch=d, specialise=False)
            for d in ("kind", "virtual")
        }
    )
    return {name: median_seconds(t) for name, t in runs.items()}


def numerics_runs(scene: tracer.Scene, reference: np.ndarray, spp: int = PROCESS_SPP) -> dict:
    """The precision choice: robust double against the tutorial's float32 algorithms."""
    runs = interleaved(
        {n: lambda n=n: tracer.render(scene, spp=spp, numerics=n) for n in ("robust", "tutorial")}
    )
    out = {}
    for name, timed in runs.items():
        de, p99, _ = _errors(timed.result.image, reference)
        out[name] = {"seconds": median_seconds(timed), "delta_e_mean": de, "delta_e_p99": p99}
    return out


def specialisation_runs(spp: int = SPECIALISATION_SPP) -> list[dict]:
    """What each specialisation buys: seconds with it and without, and whether the
    image stayed the same bytes (it must)."""
    rows = []
    for name, (file, specialisation) in SPECIALISATION_SCENES.items():
        scene = tracer.load_scene(suite_dir() / file)  # the packaged suite's, not a checkout's
        others = frozenset(SPECIALISATIONS) - {specialisation}
        runs = interleaved(
            {
                on: lambda allowed=allowed, s=scene: tracer.render(s, spp=spp, specialise=allowed)
                for on, allowed in ((True, True), (False, others))
            }
        )
        on, off = runs[True].result, runs[False].result
        rows.append(
            {
                "name": name,
                "scene": file,
                "spp": spp,
                "seconds_on": median_seconds(runs[True]),
                "seconds_off": median_seconds(runs[False]),
                "rays_on": on.rays,
                "rays_off": off.rays,
                "speedup": median_seconds(runs[False]) / median_seconds(runs[True]),
                "same_image": on.image.tobytes() == off.image.tobytes(),
            }
        )
    return rows


def whole_process_seconds(scene_path: Path, renderer: str, spp: int = PROCESS_SPP) -> float:
    """Wall time of `tracer render` as a fresh process (imports and JIT included).

    Its image goes into a temporary folder of this call's own (`tempfile`), removed
    after, so two benches at once never write one file.
    """
    with tempfile.TemporaryDirectory(prefix="tracer-bench-") as folder:
        out = Path(folder) / f"{renderer}.npy"
        start = time.perf_counter()
        subprocess.run(
            [sys.executable, "-m", "harness.cli", "render", str(scene_path), "-o", str(out),
             "--renderer", renderer, "--spp", str(spp)],
            check=True,
            capture_output=True,
        )  # fmt: skip
        return time.perf_counter() - start


def bench_scene(
    path: Path, spps: Sequence[int] = SPPS, reference_spp: int = REFERENCE_SPP, log=print
) -> SceneBench:
    """Run the whole benchmark on one scene."""
    from reference import cached_reference
    from reference.render import pass_progress

    scene = tracer.load_scene(path)
    cam = scene.camera
    bench = SceneBench(str(path), scene.info.title, cam.width, cam.height, scene.has_reflection)
    bench.reference_spp = reference_spp
    log(f"{path.name}: converged reference at {reference_spp} spp (cached after the first run)")
    start = time.perf_counter()
    with pass_progress(Progress(f"{path.name}: reference")):
        reference = cached_reference(scene, spp=reference_spp).image
    bench.reference_seconds = time.perf_counter() - start
    log(f"{path.name}: tracer and Mitsuba at each spp, in turns")
    bench.runs += curve_runs(scene, reference, spps)
    log(f"{path.name}: whole-process and thread scaling")
    for renderer in ("tracer", "mitsuba"):
        bench.process_seconds[renderer] = whole_process_seconds(path, renderer)
    # In turns, as the curves: timed one after the other, a slow spell of the
    # machine during the one-thread runs gave scaling above the core count.
    scaling = interleaved(
        {
            label: lambda t=threads: tracer.render(scene, spp=PROCESS_SPP, threads=t)
            for label, threads in (("1", 1), ("all", None))
        }
    )
    bench.thread_seconds = {label: median_seconds(timed) for label, timed in scaling.items()}
    log(f"{path.name}: dispatch by kind against virtual calls; double against float32")
    bench.dispatch_seconds = dispatch_seconds(scene)
    bench.numerics = numerics_runs(scene, reference)
    return bench
