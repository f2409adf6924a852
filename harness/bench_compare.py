"""`tracer bench --compare A B`: each timing's change from bench A to bench B, tested.

A timing is one renderer at one spp on one scene; its runs (`seconds_all`, each
timed call after the warm-up) are the samples. A change is called faster or
slower only when Welch's t-test on the logarithms of the two sets of runs gives
p < `SIGNIFICANCE` **and** the medians differ by more than `NOISE_FACTOR`; else
it is "same". The derived figures (throughput ratio, equal-error speed-up) have
one value per bench, so they are shown with their change and no test.
"""

from __future__ import annotations

import math
import statistics
from dataclasses import dataclass
from typing import Any

from tracer.atomic import quote

# The level of the t-test: below it, the two sets of runs are unlikely to share a mean.
SIGNIFICANCE = 0.05
# Changes smaller than this share of the median are never called changes, however
# significant: a shared machine drifts between runs minutes apart, which runs within
# one bench do not sample (two benches of one commit, a minute apart on this loaded
# 2-core machine, gave 5 of 14 millisecond timings "changed" at 5%). asv's default.
NOISE_FACTOR = 0.10


@dataclass(frozen=True)
class Change:
    """One timing in both benches."""

    scene: str
    renderer: str
    spp: int
    a_seconds: float
    b_seconds: float
    p_value: float | None  # None: too few runs to test

    @property
    def ratio(self) -> float:
        return self.b_seconds / self.a_seconds

    @property
    def verdict(self) -> str:
        if self.p_value is None or self.p_value >= SIGNIFICANCE:
            return "same"
        if abs(math.log(self.ratio)) <= math.log1p(NOISE_FACTOR):
            return "same"
        return "slower" if self.ratio > 1 else "faster"


def welch_p(a: list[float], b: list[float]) -> float | None:
    """Two-sided p of Welch's t-test on log times; None under two runs a side."""
    if len(a) < 2 or len(b) < 2 or min(a + b) <= 0:
        return None
    from scipy.stats import ttest_ind

    la, lb = [math.log(x) for x in a], [math.log(x) for x in b]
    if statistics.pvariance(la) == 0 and statistics.pvariance(lb) == 0:
        return 0.0 if statistics.fmean(la) != statistics.fmean(lb) else 1.0
    return float(ttest_ind(la, lb, equal_var=False).pvalue)


def _runs(record: dict[str, Any]) -> dict[tuple[str, str, int], dict[str, Any]]:
    return {
        (s["path"], r["renderer"], r["spp"]): r
        for s in record["bench"]["scenes"]
        for r in s["runs"]
    }


def compare_records(a: dict[str, Any], b: dict[str, Any]) -> list[Change]:
    """The timings present in both records, in B's order."""
    ra = _runs(a)
    out = []
    for key, run_b in _runs(b).items():
        run_a = ra.get(key)
        if run_a is None or not (run_a["seconds"] > 0 and run_b["seconds"] > 0):
            continue
        p = welch_p(run_a["seconds_all"], run_b["seconds_all"])
        out.append(Change(*key, run_a["seconds"], run_b["seconds"], p))
    return out


def derived_changes(a: dict[str, Any], b: dict[str, Any]) -> list[tuple[str, str, str, str]]:
    """(scene, figure, A, B) for the throughput ratios and equal-error speed-ups of both."""
    scenes_a = {s["path"]: s["derived"] for s in a["bench"]["scenes"]}
    rows = []
    for s in b["bench"]["scenes"]:
        da, db = scenes_a.get(s["path"]), s["derived"]
        if da is None:
            continue
        for spp, t in db["throughput"].items():
            if spp in da["throughput"]:
                old = da["throughput"][spp]["ratio"]
                rows.append((s["path"], f"throughput ratio at {spp} spp", f"x{old:.2f}",
                             f"x{t['ratio']:.2f}"))  # fmt: skip
        for target, e in db["equal_error"].items():
            if target in da["equal_error"]:
                old = da["equal_error"][target]["speedup"]
                rows.append((s["path"], f"equal-error speed-up at dE {target}",
                             _speedup(old), _speedup(e["speedup"])))  # fmt: skip
    return rows


def _speedup(s: float | None) -> str:
    return f"x{s:.1f}" if s else "not reached"


def print_comparison(a_label: str, b_label: str, a: dict, b: dict) -> list[Change]:
    """Print the comparison table; the changes."""
    changes = compare_records(a, b)
    machines = {r["environment"]["machine"]["cpu"] for r in (a, b)}
    print(f"A: {quote(a_label)}\nB: {quote(b_label)}")
    if len(machines) > 1:
        print("note: A and B ran on different machines; their times are not comparable")
    print(
        f"\n{'scene':28s} {'renderer':22s} {'spp':>5s} {'A s':>9s} {'B s':>9s} {'B/A':>7s}"
        f" {'p':>7s}  verdict"
    )
    for c in changes:
        p = "-" if c.p_value is None else f"{c.p_value:.3f}"
        name = quote(c.scene.rsplit("/", 1)[-1])
        print(
            f"{name:28.28s} {c.renderer:22.22s} {c.spp:5d} {c.a_seconds:9.4f} {c.b_seconds:9.4f}"
            f" {c.ratio:7.3f} {p:>7s}  {c.verdict}"
        )
    derived = derived_changes(a, b)
    if derived:
        print("\nderived figures (one value per bench, no test):")
        for scene, figure, va, vb in derived:
            print(f"  {quote(scene.rsplit('/', 1)[-1]):28.28s} {figure:34s} {va:>12s} -> {vb}")
    counts = {v: sum(c.verdict == v for c in changes) for v in ("faster", "slower", "same")}
    print(
        f"\n{len(changes)} timings: {counts['faster']} faster, {counts['slower']} slower,"
        f" {counts['same']} same (Welch's t-test on log times, p < {SIGNIFICANCE}, and a change"
        f" over {NOISE_FACTOR:.0%})"
    )
    return changes
