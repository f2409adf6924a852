"""Speed against error: the tracer beside Mitsuba on the benchmark scenes.

For each scene: a converged Mitsuba reference (cached); then the tracer at each
spp (plain and adaptive) and Mitsuba at the same spp with its independent,
stratified and multijitter samplers (and its stock `path` integrator where the
scene has no reflection). Every run is timed warm (median of `REPEATS` rounds
after a warm-up, more runs per round for the cheapest and more rounds where
rounds are short; Mitsuba's JIT compilation, paid in the warm-up, is reported
apart) and compared with the reference (Delta E mean / p99, SSIM). From the
curves: the throughput at equal spp, and the speed-up at equal error, where the
time each configuration needs to reach a target Delta E is interpolated on its
log-log curve.
"""

from __future__ import annotations

import math
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

import tracer
from tracer.plan import SPECIALISATIONS

from .metrics import compare_images
from .suite import suite_dir

# The converged reference: Mitsuba's stratified sampler at this spp (DESIGN: 4096 or more).
REFERENCE_SPP = 4096
SPPS = (1, 4, 16, 64, 256)
# The configurations of the curves in the order of the record's runs: the tracer's,
# then Mitsuba's (`reference.mitsuba_renders`: its samplers, then its stock `path`).
RUN_ORDER = (
    "tracer",
    "tracer-adaptive",
    "mitsuba-independent",
    "mitsuba-stratified",
    "mitsuba-multijitter",
    "mitsuba-path",
)
# Timed runs after the warm-up; the median is reported.
REPEATS = 3
# On the curves, a render whose warm-up took less than this runs again within
# each round until the round has given it this long, up to CHEAP_RUNS_PER_ROUND
# times: the cheapest points (the tracer's adaptive ones, 0.05..0.6 s) are those
# a moment's noise on a shared machine moves most, and the equal-error speed-up
# rests on them (mirrors-and-mesh at Delta E 0.005 read x8.2, x11.2 and x13.5 in
# three runs of three).
CHEAP_ROUND_SECONDS = 0.5
CHEAP_RUNS_PER_ROUND = 3
# And at an spp whose rounds are short, rounds go on past REPEATS until they have
# lasted CURVE_SPAN_SECONDS, up to MAX_ROUNDS: this machine's slow spells last a
# second or two, as long as three whole rounds at 1 or 4 spp, and one that fell on
# two of the three moved a 4-spp throughput ratio from x3.6 to x2.85 (mirrors-and-
# mesh) and another x3.6 to x2.9 (showcase-640). Rounds at 16 spp and more take
# 4 s or longer, so there it stays REPEATS.
CURVE_SPAN_SECONDS = 10.0
MAX_ROUNDS = 9
# Target errors of the equal-error speed-up: near-converged, and the default gate.
TARGET_ERRORS = (0.005, 0.05)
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


@dataclass(frozen=True)
class Run:
    """One configuration at one spp: times and errors against the converged reference."""

    renderer: str  # "tracer", "tracer-adaptive", "mitsuba-<sampler>", "mitsuba-path"
    spp: int
    mean_spp: float
    seconds: float  # warm: the median of the timed runs
    seconds_all: tuple[float, ...]
    compile_seconds: float | None  # Mitsuba's JIT compilation, in the warm-up
    delta_e_mean: float
    delta_e_p99: float
    ssim: float
    rays: int | None  # traced rays, where the renderer counts them

    @property
    def msamples_per_second(self) -> float:
        return self.mean_spp * self.pixels / self.seconds / 1e6 if self.seconds else math.nan

    pixels: int = 0


@dataclass
class SceneBench:
    path: str
    title: str
    width: int
    height: int
    has_reflection: bool
    runs: list[Run] = field(default_factory=list)
    process_seconds: dict[str, float] = field(default_factory=dict)
    thread_seconds: dict[str, float] = field(default_factory=dict)
    dispatch_seconds: dict[str, float] = field(default_factory=dict)
    numerics: dict[str, dict[str, float]] = field(default_factory=dict)
    reference_seconds: float = 0.0
    reference_spp: int = REFERENCE_SPP


@dataclass(frozen=True)
class Timed:
    """A warm-up call, then `repeats` timed calls of the same render."""

    warmup: object  # the warm-up's result: Mitsuba's JIT compilation is paid here
    result: object  # the last timed call's result
    times: list[float]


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
        statistics.median(timed.times),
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


def interleaved(
    renders: dict[str, Callable[[], object]],
    repeats: int = REPEATS,
    round_seconds: float = 0.0,
    span_seconds: float = 0.0,
    max_repeats: int | None = None,
) -> dict[str, Timed]:
    """A warm-up call of each render, then `repeats` rounds that time each in turn,
    so that a slow spell of a shared machine falls on all of them alike.
    With `round_seconds`, a render whose warm-up was quicker runs several times in
    each round (`runs_per_round`), so its median comes from more runs. With
    `span_seconds`, more rounds follow until the rounds have lasted that long, up
    to `max_repeats` in all."""
    warmups, runs = {}, {}
    for name, render in renders.items():
        start = time.perf_counter()
        warmups[name] = render()
        runs[name] = runs_per_round(time.perf_counter() - start, round_seconds)
    results = dict(warmups)
    times: dict[str, list[float]] = {name: [] for name in renders}
    most = max(repeats, max_repeats or repeats)
    began = time.perf_counter()
    for done in range(most):
        if done >= repeats and time.perf_counter() - began >= span_seconds:
            break
        for name, render in renders.items():
            for _ in range(runs[name]):
                start = time.perf_counter()
                results[name] = render()
                times[name].append(time.perf_counter() - start)
    return {name: Timed(warmups[name], results[name], times[name]) for name in renders}


def runs_per_round(warmup_seconds: float, round_seconds: float) -> int:
    """Runs of a render per round: enough to fill `round_seconds`, 1 to CHEAP_RUNS_PER_ROUND."""
    if round_seconds <= 0.0 or warmup_seconds >= round_seconds:
        return 1
    return min(CHEAP_RUNS_PER_ROUND, math.ceil(round_seconds / max(warmup_seconds, 1e-6)))


def _median(timed: Timed) -> float:
    return statistics.median(timed.times)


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
    return {name: _median(t) for name, t in runs.items()}


def numerics_runs(scene: tracer.Scene, reference: np.ndarray, spp: int = PROCESS_SPP) -> dict:
    """The precision choice: robust double against the tutorial's float32 algorithms."""
    runs = interleaved(
        {n: lambda n=n: tracer.render(scene, spp=spp, numerics=n) for n in ("robust", "tutorial")}
    )
    out = {}
    for name, timed in runs.items():
        de, p99, _ = _errors(timed.result.image, reference)
        out[name] = {"seconds": _median(timed), "delta_e_mean": de, "delta_e_p99": p99}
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
                "seconds_on": _median(runs[True]),
                "seconds_off": _median(runs[False]),
                "rays_on": on.rays,
                "rays_off": off.rays,
                "speedup": _median(runs[False]) / _median(runs[True]),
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


def time_to_error(runs: list[Run], target: float) -> float | None:
    """Seconds a configuration needs to reach `target` Delta E mean, interpolated
    linearly in log(time) against log(error) between the runs that bracket it."""
    points = sorted((r.seconds, r.delta_e_mean) for r in runs if r.seconds > 0)
    for (t0, e0), (t1, e1) in zip(points, points[1:], strict=False):
        if e0 >= target >= e1 and e0 > 0 and e1 > 0 and e0 != e1:
            f = (math.log(e0) - math.log(target)) / (math.log(e0) - math.log(e1))
            return math.exp(math.log(t0) + f * (math.log(t1) - math.log(t0)))
    if points and points[0][1] <= target:
        return points[0][0]  # already reached by the cheapest run
    return None


def derived(bench: SceneBench) -> dict:
    """Throughput ratios at equal spp and speed-ups at equal error."""
    by = {}
    for r in bench.runs:
        by.setdefault(r.renderer, []).append(r)
    out: dict = {"throughput": {}, "equal_error": {}}
    tracer_plain = {r.spp: r for r in by.get("tracer", [])}
    strat = {r.spp: r for r in by.get("mitsuba-stratified", [])}
    for spp in sorted(set(tracer_plain) & set(strat)):
        t, m = tracer_plain[spp], strat[spp]
        out["throughput"][spp] = {
            "tracer_msps": t.msamples_per_second,
            "mitsuba_msps": m.msamples_per_second,
            "ratio": m.seconds / t.seconds,
            "tracer_mrays_per_s": (t.rays or 0) / t.seconds / 1e6,
        }
    for target in TARGET_ERRORS:
        times = {name: time_to_error(runs, target) for name, runs in by.items()}
        mitsuba = {k: v for k, v in times.items() if k.startswith("mitsuba") and v}
        ours = {k: v for k, v in times.items() if k.startswith("tracer") and v}
        best_m = min(mitsuba.items(), key=lambda kv: kv[1]) if mitsuba else None
        best_t = min(ours.items(), key=lambda kv: kv[1]) if ours else None
        out["equal_error"][str(target)] = {
            "times": times,
            "fastest_mitsuba": best_m[0] if best_m else None,
            "fastest_tracer": best_t[0] if best_t else None,
            "speedup": best_m[1] / best_t[1] if best_m and best_t else None,
        }
    ts = bench.thread_seconds
    if ts.get("1") and ts.get("all"):
        out["thread_scaling"] = ts["1"] / ts["all"]
    ds = bench.dispatch_seconds
    if ds.get("kind") and ds.get("virtual"):
        out["virtual_over_kind"] = ds["virtual"] / ds["kind"]
    return out


def bench_scene(
    path: Path, spps: Sequence[int] = SPPS, reference_spp: int = REFERENCE_SPP, log=print
) -> SceneBench:
    """Run the whole benchmark on one scene."""
    from reference import cached_reference

    scene = tracer.load_scene(path)
    cam = scene.camera
    bench = SceneBench(str(path), scene.info.title, cam.width, cam.height, scene.has_reflection)
    bench.reference_spp = reference_spp
    log(f"{path.name}: converged reference at {reference_spp} spp (cached after the first run)")
    start = time.perf_counter()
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
    bench.thread_seconds = {label: _median(timed) for label, timed in scaling.items()}
    log(f"{path.name}: dispatch by kind against virtual calls; double against float32")
    bench.dispatch_seconds = dispatch_seconds(scene)
    bench.numerics = numerics_runs(scene, reference)
    return bench


def bench_record_scene(bench: SceneBench) -> dict:
    runs = [{**asdict(r), "msamples_per_second": r.msamples_per_second} for r in bench.runs]
    return {
        "path": bench.path,
        "title": bench.title,
        "size": [bench.width, bench.height],
        "has_reflection": bench.has_reflection,
        "reference_spp": bench.reference_spp,
        "reference_seconds": bench.reference_seconds,
        "runs": runs,
        "process_seconds": bench.process_seconds,
        "thread_seconds": bench.thread_seconds,
        "dispatch_seconds": bench.dispatch_seconds,
        "numerics": bench.numerics,
        "derived": derived(bench),
    }
