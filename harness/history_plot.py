"""The bench history in the report: per machine and scene, speed-ups over commits.

Each plot has one line per figure (the tracer / anchor throughput ratio at each
spp, the equal-error speed-up at each target Delta E), one point per stored
bench, oldest left, labelled by commit; the y axis is logarithmic, as ratios
are. Drawn by the same SVG template as the time-against-error plots.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from .bench_history import Entry, machine_entries, machines
from .plots import HEIGHT, MARGIN, WIDTH, Series, TimeErrorPlot, log_range

# Line colours in order (the plots' palette, distinguishable in print).
_PALETTE = ("#d62728", "#1f77b4", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#17becf")


def _figures(scene: dict[str, Any]) -> dict[str, float]:
    d = scene["derived"]
    out = {f"throughput x at {spp} spp": t["ratio"] for spp, t in d["throughput"].items()}
    for target, e in d["equal_error"].items():
        if e["speedup"]:
            out[f"equal-error x at dE {target}"] = e["speedup"]
    return {k: v for k, v in out.items() if v and v > 0 and math.isfinite(v)}


def history_plot(title: str, points: list[tuple[str, dict[str, float]]]) -> TimeErrorPlot | None:
    """`points`: (commit label, figure -> value) per bench, oldest first."""
    values = [v for _, figs in points for v in figs.values()]
    if not values:
        return None
    y0, y1 = log_range(values)
    w, h = WIDTH - 2 * MARGIN, HEIGHT - 2 * MARGIN
    step = w / max(1, len(points) - 1)

    def sx(i: int) -> float:
        return MARGIN + (i * step if len(points) > 1 else w / 2)

    def sy(v: float) -> float:
        return MARGIN + (y1 - math.log10(v)) / (y1 - y0) * h

    names = sorted({n for _, figs in points for n in figs})
    series = []
    for k, name in enumerate(names):
        line = [(i, label, figs[name]) for i, (label, figs) in enumerate(points) if name in figs]
        xy = [(sx(i), sy(v)) for i, _, v in line]
        series.append(
            Series(
                name=name,
                colour=_PALETTE[k % len(_PALETTE)],
                points=" ".join(f"{x:.1f},{y:.1f}" for x, y in xy),
                dots=tuple(
                    (x, y, f"{label}: {name} x{v:.2f}")
                    for (x, y), (_, label, v) in zip(xy, line, strict=True)
                ),
                legend_y=MARGIN + 12 + 13 * k,
            )
        )
    every = max(1, math.ceil(len(points) / 8))  # at most 8 commit labels fit
    return TimeErrorPlot(
        title=title,
        width=WIDTH,
        height=HEIGHT,
        frame=(MARGIN, MARGIN, w, h),
        x_ticks=tuple((sx(i), label) for i, (label, _) in enumerate(points) if i % every == 0),
        y_ticks=tuple((sy(10.0**k), f"x{10.0**k:g}") for k in range(y0, y1 + 1)),
        targets=((sy(1.0), "x1: as fast"),) if y0 <= 0 <= y1 else (),
        series=tuple(series),
        x_label="commit (oldest left)",
        y_label="tracer speed-up",
    )


def _machine_plots(machine: str, entries: list[Entry]) -> list[dict[str, Any]]:
    scenes: dict[str, list[tuple[str, dict[str, float]]]] = {}
    titles: dict[str, str] = {}
    for e in entries:
        for s in e.record["bench"]["scenes"]:
            titles[s["path"]] = s["title"]
            scenes.setdefault(s["path"], []).append((e.commit[:7], _figures(s)))
    return [
        {
            "machine": machine,
            "title": titles[path],
            "benches": len(points),
            "plot": history_plot(f"{titles[path]} on {machine}", points),
        }
        for path, points in scenes.items()
    ]


def read_history(history: Path) -> list[dict[str, Any]]:
    """Per machine folder and bench scene: its plot over the stored benches.

    Every record is read as untrusted input (`tracer.SceneError` names a bad one).
    """
    return [p for m in machines(history) for p in _machine_plots(m.name, machine_entries(m))]
