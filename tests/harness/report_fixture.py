"""A small synthetic conformance run for report tests, and the other inputs a report
shows (a bench record, a hard-case table) from their real writers: no renderer needed."""

from __future__ import annotations

import sys
import types
from pathlib import Path

import numpy as np

from harness.bench_records import Run, SceneBench
from harness.conform import FeatureVerdict, SceneResult, SuiteResult
from harness.gates import Limits
from harness.hardcases.record import COLUMNS, CaseRecord
from harness.hardcases.registry import Run as HardCaseRun
from harness.hardcases.table import write_table
from harness.metrics import compare_images
from harness.results import conform_record

HOSTILE_TITLE = '<script>window.__pwned = 1</script><img src=x onerror="window.__pwned = 2">'
BENCH_SCENE = Path(__file__).resolve().parents[2] / "scenes" / "bench" / "showcase-640.toml"


def scene_result(
    name: str,
    title: str,
    broken: bool,
    path: str | None = None,
    description: str = "a <b>description</b> & more",
) -> SceneResult:
    rng = np.random.default_rng(len(name))
    a = rng.uniform(0.1, 0.8, (30, 40, 3)).astype(np.float32)
    b = a.copy()
    if broken:
        b[5:15, 10:20] *= 1.5
    maps = compare_images(a, b, flip=True)
    limits = Limits()
    overall = maps.metrics()
    failures = tuple(f"image: {f}" for f in limits.failures(overall))
    verdict = FeatureVerdict("sphere", not failures, overall, 1200, 1200, failures)
    return SceneResult(
        path=path or f"scenes/{name}.toml",
        title=title,
        description=description,
        features=("sphere",),
        passed=not failures,
        limits=limits,
        exposure=1.0,
        overall=overall,
        verdicts={"sphere": verdict},
        failures=failures,
        warnings=(),
        tracer_seconds=0.01,
        reference_seconds=0.5,
        reference_cached=False,
        reference_variant="llvm_ad_rgb",
        mitsuba_version="3.9.1",
        spp=16,
        reference_spp=64,
        images={
            "tracer": a,
            "reference": b,
            "delta_e": maps.delta_e.astype(np.float32),
            "ssim": maps.ssim.astype(np.float32),
            "flip": maps.flip.astype(np.float32),
        },
    )


def synthetic_suite() -> tuple[SuiteResult, dict]:
    suite = SuiteResult(
        [
            scene_result("good-scene", "A passing scene", False),
            scene_result("bad-scene", HOSTILE_TITLE, True),
        ],
        seconds=1.5,
    )
    return suite, conform_record(suite)


def suite_of(results: list[SceneResult]) -> tuple[SuiteResult, dict]:
    """A run of these scene results and its results record."""
    suite = SuiteResult(results, seconds=1.5)
    return suite, conform_record(suite)


def _bench_run(renderer: str, spp: int, seconds: float, error: float) -> Run:
    return Run(renderer, spp, spp, seconds, (seconds,), None, error, 10 * error, 0.99, spp, 100)


def _scene_bench(path: Path, spps, reference_spp: int = 4096) -> SceneBench:
    bench = SceneBench(str(path), "Bench <scene>", 10, 10, False, reference_seconds=2.0)
    for renderer, rate in (("tracer", 0.01), ("mitsuba-stratified", 0.03)):
        bench.runs += [_bench_run(renderer, spp, rate * spp, 0.5 * spp**-0.75) for spp in spps]
    bench.process_seconds = {"tracer": 0.5, "mitsuba": 3.0}
    bench.thread_seconds = {"1": 1.8, "all": 1.0}
    bench.dispatch_seconds = {"kind": 1.0, "virtual": 1.1}
    bench.numerics = {n: {"seconds": 0.1, "delta_e_mean": 0.01, "delta_e_p99": 0.1} for n in "ab"}
    return bench


SPECIALISATION = {
    "name": "no shadow rays (lone sphere)",
    "scene": "sphere-one-light.toml",
    "spp": 16,
    "seconds_on": 0.1,
    "seconds_off": 0.2,
    "rays_on": 10,
    "rays_off": 20,
    "speedup": 2.0,
    "same_image": True,
}


def write_bench(monkeypatch, json_path: Path | None = None, report: Path | None = None) -> dict:
    """`tracer bench` itself writes its JSON, with made-up timings in place of renders."""
    from harness.commands import bench as command

    monkeypatch.setattr(command, "bench_scene", _scene_bench)
    monkeypatch.setattr(command, "specialisation_runs", lambda: [dict(SPECIALISATION)])
    reference = types.ModuleType("reference")
    reference.variant_and_version = lambda: ("llvm_ad_rgb", "3.9.1")
    monkeypatch.setitem(sys.modules, "reference", reference)
    return command.run_bench([BENCH_SCENE], [1, 4, 16], json_path, report, specialisations=True)


def hard_case_run() -> HardCaseRun:
    """Two hard cases, one with a non-finite and a missing figure."""
    figures = {c: 0.0 for c in COLUMNS}
    records = (
        CaseRecord(
            "far-sphere-1e4", "a <b>far</b> sphere", "closed form", "wrong hits", "%", figures
        ),  # fmt: skip
        CaseRecord(
            "grazing-plane",
            "rays along a plane",
            "exact",
            "misses",
            "per million",
            {**figures, "tutorial": float("inf"), "mitsuba": None},
            samples=10,
        ),  # fmt: skip
    )
    return HardCaseRun(records, "3.9.1", "llvm_ad_rgb")


def write_hard_cases(path: Path) -> Path:
    """`python -m harness.hardcases --json` itself writes its table."""
    return write_table(hard_case_run(), path)
