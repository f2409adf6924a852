"""What the report shows of a bench record: per scene, its plot and headline figures."""

from __future__ import annotations

from .bench_analysis import TARGET_ERRORS
from .plots import time_error_plot


def _headlines(scene: dict) -> list[tuple[str, str]]:
    """The figures a reader of the report wants beside a scene's plot."""
    d = scene["derived"]
    rows = []
    for spp, t in d["throughput"].items():
        rows.append((f"throughput at {spp} spp, tracer / Mitsuba anchor", f"x{t['ratio']:.2f}"))
        if t.get("aov_ratio") is not None:
            rows.append(
                (f"throughput at {spp} spp, tracer / AOV integrator", f"x{t['aov_ratio']:.2f}")
            )
    for target, e in d["equal_error"].items():
        s = e["speedup"]
        rows.append(
            (
                f"equal-error speed-up at Delta E {target}",
                f"x{s:.1f} ({e['fastest_tracer']} vs {e['fastest_mitsuba']})"
                if s
                else "not reached",
            )
        )
    if "thread_scaling" in d:
        rows.append(("thread scaling, 1 core to all", f"x{d['thread_scaling']:.2f}"))
    if "virtual_over_kind" in d:
        rows.append(
            ("virtual dispatch / dispatch by kind (time)", f"x{d['virtual_over_kind']:.3f}")
        )
    for name, n in scene.get("numerics", {}).items():
        rows.append(
            (f"numerics {name}, 16 spp", f"{n['seconds']:.3f} s, Delta E {n['delta_e_mean']:.4f}")
        )
    return rows


def bench_plots(record: dict) -> list[dict]:
    """Per scene: its time-against-error plot (None: nothing to plot) and headline figures."""
    return [
        {
            "title": s["title"],
            "plot": time_error_plot(s["title"], s["runs"], TARGET_ERRORS),
            "headlines": _headlines(s),
        }
        for s in record["bench"]["scenes"]
    ]
