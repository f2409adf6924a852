"""Log-log plots of time against error, as inline SVG (no plotting library needed)."""

from __future__ import annotations

import math
from html import escape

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


def _log_range(values: list[float]) -> tuple[float, float]:
    lo, hi = math.log10(min(values)), math.log10(max(values))
    return math.floor(lo), math.ceil(hi) if math.ceil(hi) > math.floor(lo) else math.floor(lo) + 1


def time_error_svg(title: str, runs: list[dict], targets: tuple[float, ...] = ()) -> str:
    """`runs`: dicts with renderer, seconds, delta_e_mean; one polyline per renderer."""
    pts = [r for r in runs if r["seconds"] > 0 and r["delta_e_mean"] and r["delta_e_mean"] > 0]
    if not pts:
        return ""
    x0, x1 = _log_range([r["seconds"] for r in pts])
    y0, y1 = _log_range([r["delta_e_mean"] for r in pts] + list(targets))
    w, h = WIDTH - 2 * MARGIN, HEIGHT - 2 * MARGIN

    def sx(t: float) -> float:
        return MARGIN + (math.log10(t) - x0) / (x1 - x0) * w

    def sy(e: float) -> float:
        return MARGIN + (y1 - math.log10(e)) / (y1 - y0) * h

    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" '
        f'viewBox="0 0 {WIDTH} {HEIGHT}" font-family="sans-serif" font-size="11">',
        f'<text x="{WIDTH / 2}" y="18" text-anchor="middle" font-size="13">{escape(title)}</text>',
        f'<rect x="{MARGIN}" y="{MARGIN}" width="{w}" height="{h}" fill="none" stroke="#888"/>',
    ]
    for k in range(x0, x1 + 1):
        x = sx(10.0**k)
        out.append(f'<line x1="{x}" y1="{MARGIN}" x2="{x}" y2="{MARGIN + h}" stroke="#eee"/>')
        out.append(f'<text x="{x}" y="{MARGIN + h + 14}" text-anchor="middle">1e{k} s</text>')
    for k in range(y0, y1 + 1):
        y = sy(10.0**k)
        out.append(f'<line x1="{MARGIN}" y1="{y}" x2="{MARGIN + w}" y2="{y}" stroke="#eee"/>')
        out.append(f'<text x="{MARGIN - 4}" y="{y + 4}" text-anchor="end">1e{k}</text>')
    for target in targets:
        y = sy(target)
        out.append(
            f'<line x1="{MARGIN}" y1="{y}" x2="{MARGIN + w}" y2="{y}" stroke="#aaa" '
            f'stroke-dasharray="4 3"/><text x="{MARGIN + w - 2}" y="{y - 3}" text-anchor="end" '
            f'fill="#777">dE {target}</text>'
        )
    out.append(
        f'<text x="{MARGIN + w / 2}" y="{HEIGHT - 12}" text-anchor="middle">wall time (warm)</text>'
        f'<text x="14" y="{MARGIN + h / 2}" transform="rotate(-90 14 {MARGIN + h / 2})" '
        'text-anchor="middle">Delta E mean</text>'
    )
    names = sorted({r["renderer"] for r in pts}, key=list(_COLOURS).index)
    for i, name in enumerate(names):
        colour = _COLOURS.get(name, "#333")
        line = sorted((r for r in pts if r["renderer"] == name), key=lambda r: r["seconds"])
        coords = " ".join(f"{sx(r['seconds']):.1f},{sy(r['delta_e_mean']):.1f}" for r in line)
        out.append(
            f'<polyline points="{coords}" fill="none" stroke="{colour}" stroke-width="1.5"/>'
        )
        for r in line:
            out.append(
                f'<circle cx="{sx(r["seconds"]):.1f}" cy="{sy(r["delta_e_mean"]):.1f}" r="2.5" '
                f'fill="{colour}"><title>{escape(name)} {r["spp"]} spp</title></circle>'
            )
        ly = MARGIN + 12 + 13 * i
        out.append(
            f'<line x1="{MARGIN + 8}" y1="{ly - 4}" x2="{MARGIN + 24}" y2="{ly - 4}" '
            f'stroke="{colour}" stroke-width="2"/>'
            f'<text x="{MARGIN + 28}" y="{ly}">{escape(name)}</text>'
        )
    out.append("</svg>")
    return "".join(out)
