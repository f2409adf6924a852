"""Timing renders on a shared machine: a warm-up, then rounds that take turns.

Each render is timed warm, the median of `REPEATS` rounds or more after a
warm-up call; renders are interleaved round by round, so a slow spell of the
machine falls on all of them alike.
"""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass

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


@dataclass(frozen=True)
class Timed:
    """A warm-up call, then `repeats` timed calls of the same render."""

    warmup: object  # the warm-up's result: Mitsuba's JIT compilation is paid here
    result: object  # the last timed call's result
    times: list[float]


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


def median_seconds(timed: Timed) -> float:
    """The reported time of a render: the median of its timed calls."""
    return statistics.median(timed.times)
