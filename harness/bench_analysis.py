"""What the bench's runs say: throughput at equal spp and speed-up at equal error.

The time each configuration needs to reach a target Delta E is interpolated on
its log-log curve of time against error. Mitsuba's figures are the anchor's
(`harness.bench_renderers`); the AOV integrator has throughput ratios of its
own, apart, and is never the fastest Mitsuba at equal error.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from .bench_renderers import ANCHOR_RENDERER, AOV_RENDERER, is_anchor

if TYPE_CHECKING:
    from .bench_records import Run, SceneBench

# Target errors of the equal-error speed-up: near-converged, and the default gate.
TARGET_ERRORS = (0.005, 0.05)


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


def _throughput(t: Run, m: Run, aov: Run | None) -> dict:
    """The tracer against the anchor at one spp, and against the AOV integrator."""
    return {
        "tracer_msps": t.msamples_per_second,
        "mitsuba_msps": m.msamples_per_second,
        "ratio": m.seconds / t.seconds,
        "tracer_mrays_per_s": (t.rays or 0) / t.seconds / 1e6,
        "mitsuba_compile_seconds": m.compile_seconds,
        "aov_msps": aov.msamples_per_second if aov else None,
        "aov_ratio": aov.seconds / t.seconds if aov else None,
    }


def derived(bench: SceneBench) -> dict:
    """Throughput ratios at equal spp (against the anchor, and against the AOV
    integrator apart) and speed-ups at equal error (the anchor's configurations)."""
    by = {}
    for r in bench.runs:
        by.setdefault(r.renderer, []).append(r)
    out: dict = {"throughput": {}, "equal_error": {}}
    tracer_plain = {r.spp: r for r in by.get("tracer", [])}
    anchor = {r.spp: r for r in by.get(ANCHOR_RENDERER, [])}
    aov = {r.spp: r for r in by.get(AOV_RENDERER, [])}
    for spp in sorted(set(tracer_plain) & set(anchor)):
        out["throughput"][spp] = _throughput(tracer_plain[spp], anchor[spp], aov.get(spp))
    for target in TARGET_ERRORS:
        times = {name: time_to_error(runs, target) for name, runs in by.items()}
        mitsuba = {k: v for k, v in times.items() if is_anchor(k) and v}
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
