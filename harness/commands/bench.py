"""`tracer bench`: speed against error, the tracer beside Mitsuba, in one run."""

from __future__ import annotations

import time
from collections.abc import Sequence
from datetime import UTC, datetime
from pathlib import Path

from ..bench import BENCH_SCENES, SPPS, TARGET_ERRORS, bench_record_scene, bench_scene
from ..errors import UsageError
from ..plots import time_error_svg
from ..results import SCHEMA, SCHEMA_VERSION, environment, finite_json, write_json


def _print_scene(record: dict) -> None:
    print(f"\n{record['path']} ({record['size'][0]}x{record['size'][1]})")
    print(f"  {'renderer':22s} {'spp':>5s} {'mean spp':>8s} {'time s':>8s} {'Msamp/s':>8s}"
          f" {'dE mean':>8s} {'dE p99':>7s} {'SSIM':>8s}")  # fmt: skip
    for r in record["runs"]:
        print(
            f"  {r['renderer']:22s} {r['spp']:5d} {r['mean_spp']:8.1f} {r['seconds']:8.3f}"
            f" {r['msamples_per_second']:8.1f} {r['delta_e_mean']:8.4f} {r['delta_e_p99']:7.3f}"
            f" {r['ssim']:8.5f}"
        )
    d = record["derived"]
    for spp, t in d["throughput"].items():
        print(f"  throughput at {spp} spp: tracer/Mitsuba-stratified x{t['ratio']:.2f}")
    for target, e in d["equal_error"].items():
        s = e["speedup"]
        text = f"x{s:.1f} ({e['fastest_tracer']} vs {e['fastest_mitsuba']})" if s else "not reached"
        print(f"  equal-error speed-up at dE {target}: {text}")
    if "thread_scaling" in d:
        print(f"  thread scaling (1 vs all cores): x{d['thread_scaling']:.2f}")
    p = record["process_seconds"]
    print(f"  whole process at 16 spp: tracer {p['tracer']:.2f} s, Mitsuba {p['mitsuba']:.2f} s")


def bench_plots(record: dict) -> list[dict]:
    """Inline SVG time-against-error plots, one per scene, for the report."""
    return [
        {"title": s["title"], "svg": time_error_svg(s["title"], s["runs"], TARGET_ERRORS)}
        for s in record["bench"]["scenes"]
    ]


def run_bench(
    scenes: Sequence[str | Path] = (),
    spps: Sequence[int] = SPPS,
    json_path: str | Path | None = None,
    report: str | Path | None = None,
) -> dict:
    """Benchmark `scenes` (default: scenes/bench/), print the tables, write the JSON."""
    paths = [Path(p) for p in scenes] or sorted(BENCH_SCENES.glob("*.toml"))
    for p in paths:
        if not p.is_file():
            raise UsageError(f"{p}: no such scene file")
    start = time.perf_counter()
    records = []
    for p in paths:
        records.append(bench_record_scene(bench_scene(p, spps)))
        _print_scene(records[-1])
    variant = None
    try:
        from reference import choose_variant

        variant = choose_variant()
        import mitsuba

        mitsuba_version = mitsuba.__version__
    except ImportError:
        mitsuba_version = None
    record = {
        "schema": SCHEMA,
        "schema_version": SCHEMA_VERSION,
        "kind": "bench",
        "created": datetime.now(UTC).isoformat(timespec="seconds"),
        "environment": environment(mitsuba_version, variant),
        "faults": [],
        "seconds": time.perf_counter() - start,
        "bench": {"spps": list(spps), "targets": list(TARGET_ERRORS), "scenes": records},
    }
    record = finite_json(record)
    if json_path:
        write_json(record, json_path)
    if report:
        write_json(record, Path(report) / "bench.json")
        print(
            f"bench results: {Path(report) / 'bench.json'} (the next conform --report shows them)"
        )
    return record
