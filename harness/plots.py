"""Log-log plots of time against error: the geometry, which `templates/time_error.svg.j2`
draws as inline SVG (no plotting library needed, and every label escaped by the template)."""

from __future__ import annotations

import math
from dataclasses import dataclass

# One colour per configuration, distinguishable in print and for most colour vision.
_COLOURS = {
    "tracer": "#d62728",
    "tracer-adaptive": "#ff7f0e",
    "mitsuba-independent": "#1f77b4",
    "mitsuba-stratified": "#2ca02c",
    "mitsuba-multijitter": "#9467bd",
    "mitsuba-path": "#8c564b",
}
WIDTH, HEIGHT, MARGIN = 560, 360, 60
_OTHER_COLOUR = "#333"


@dataclass(frozen=True)
class Series:
    """One renderer's line: its points, its dots with their tooltips, its legend row."""

    name: str
    colour: str
    points: str  # the polyline's "x,y x,y ..."
    dots: tuple[tuple[float, float, str], ...]  # x, y, tooltip
    legend_y: float


@dataclass(frozen=True)
class TimeErrorPlot:
    """What the SVG draws, in its own pixel coordinates."""

    title: str
    width: int
    height: int
    frame: tuple[float, float, float, float]  # x, y, width, height of the axes' box
    x_ticks: tuple[tuple[float, str], ...]  # x, label
    y_ticks: tuple[tuple[float, str], ...]  # y, label
    targets: tuple[tuple[float, str], ...]  # y, label of a dashed target line
    series: tuple[Series, ...]
    x_label: str = "wall time (warm)"
    y_label: str = "Delta E mean"


def log_range(values: list[float]) -> tuple[float, float]:
    lo, hi = math.log10(min(values)), math.log10(max(values))
    return math.floor(lo), math.ceil(hi) if math.ceil(hi) > math.floor(lo) else math.floor(lo) + 1


def _order(name: str) -> tuple[int, str]:
    """Known configurations in their colour order, any other after them by name."""
    known = list(_COLOURS)
    return (known.index(name) if name in known else len(known), name)


def time_error_plot(
    title: str, runs: list[dict], targets: tuple[float, ...] = ()
) -> TimeErrorPlot | None:
    """`runs`: dicts with renderer, spp, seconds, delta_e_mean; one line per renderer.

    None when no run has a positive time and error (nothing to put on log axes).
    """
    pts = [r for r in runs if r["seconds"] > 0 and r["delta_e_mean"] > 0]
    if not pts:
        return None
    x0, x1 = log_range([r["seconds"] for r in pts])
    y0, y1 = log_range([r["delta_e_mean"] for r in pts] + [t for t in targets if t > 0])
    w, h = WIDTH - 2 * MARGIN, HEIGHT - 2 * MARGIN

    def sx(t: float) -> float:
        return MARGIN + (math.log10(t) - x0) / (x1 - x0) * w

    def sy(e: float) -> float:
        return MARGIN + (y1 - math.log10(e)) / (y1 - y0) * h

    series = []
    for i, name in enumerate(sorted({r["renderer"] for r in pts}, key=_order)):
        line = sorted((r for r in pts if r["renderer"] == name), key=lambda r: r["seconds"])
        xy = [(sx(r["seconds"]), sy(r["delta_e_mean"])) for r in line]
        series.append(
            Series(
                name=name,
                colour=_COLOURS.get(name, _OTHER_COLOUR),
                points=" ".join(f"{x:.1f},{y:.1f}" for x, y in xy),
                dots=tuple(
                    (x, y, f"{name} {r['spp']} spp") for (x, y), r in zip(xy, line, strict=True)
                ),
                legend_y=MARGIN + 12 + 13 * i,
            )
        )
    return TimeErrorPlot(
        title=title,
        width=WIDTH,
        height=HEIGHT,
        frame=(MARGIN, MARGIN, w, h),
        x_ticks=tuple((sx(10.0**k), f"1e{k} s") for k in range(x0, x1 + 1)),
        y_ticks=tuple((sy(10.0**k), f"1e{k}") for k in range(y0, y1 + 1)),
        targets=tuple((sy(t), f"dE {t}") for t in targets if t > 0),
        series=tuple(series),
    )
