"""`tracer conform`: the conformance suite, its table, its results and its report."""

from __future__ import annotations

from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import tracer

from ..conform import SceneResult, SuiteResult, conform_scene, select_scenes
from ..errors import UsageError
from ..results import conform_record, write_json

DEFAULT_SCENES = Path(__file__).resolve().parents[2] / "scenes"


def _row(s: SceneResult) -> str:
    o = s.overall
    marks = " ".join(("+" if v.passed else "-") + f for f, v in s.verdicts.items())
    name = Path(s.path).stem
    verdict = "PASS" if s.passed else "FAIL"
    return (
        f"{verdict}  {name:28.28s} SSIM {o.ssim:.5f}  dE mean {o.delta_e_mean:.4f}"
        f"  p99 {o.delta_e_p99:.3f}  {marks}"
    )


def _print_summary(suite: SuiteResult) -> None:
    print()
    for f, v in suite.feature_verdicts().items():
        print(f"  {'pass' if v['passed'] else 'FAIL'}  {f:18s} ({len(v['scenes'])} scenes)")
    failed = [s for s in suite.scenes if not s.passed]
    for s in failed:
        print(f"\n{s.path}:")
        for line in s.failures:
            print(f"  {line}")
    n = len(suite.scenes)
    print(f"\n{n - len(failed)} passed, {len(failed)} failed ({suite.seconds:.1f} s)")
    if suite.faults:
        print(f"planted faults: {', '.join(suite.faults)} (a testing aid, not a real run)")


def _run_one(args: tuple) -> SceneResult:
    path, faults, refresh, variant, keep, allow_outside = args
    scene = tracer.load_scene(path, allow_outside=allow_outside)
    return conform_scene(scene, faults=faults, refresh=refresh, variant=variant, keep_images=keep)


def run_conform(
    scenes: Sequence[str | Path] = (),
    feature: str | None = None,
    jobs: int = 1,
    report: str | Path | None = None,
    failures_only: bool = False,
    refresh: bool = False,
    faults: Sequence[str] = (),
    variant: str | None = None,
    json_path: str | Path | None = None,
    allow_outside: bool = False,
) -> SuiteResult:
    """Run the suite over `scenes` (default: scenes/), print the table, write results."""
    import time

    try:
        selected = select_scenes(scenes or [DEFAULT_SCENES], feature, allow_outside)
    except ValueError as err:
        raise UsageError(str(err)) from None
    if not selected:
        raise UsageError("no scenes selected")
    if jobs < 1:
        raise UsageError(f"-j: expected at least 1, got {jobs}")
    keep = report is not None
    tasks = [(s.path, tuple(faults), refresh, variant, keep, allow_outside) for s in selected]
    start = time.perf_counter()
    results: list[SceneResult] = []
    if jobs == 1:
        for t in tasks:
            results.append(_run_one(t))
            print(_row(results[-1]), flush=True)
    else:
        import multiprocessing

        ctx = multiprocessing.get_context("spawn")
        with ProcessPoolExecutor(max_workers=jobs, mp_context=ctx) as pool:
            for r in pool.map(_run_one, tasks):
                results.append(r)
                print(_row(r), flush=True)
    suite = SuiteResult(results, time.perf_counter() - start, tuple(faults))
    _print_summary(suite)
    record = conform_record(suite)
    if json_path:
        write_json(record, json_path)
    if report is not None:
        from ..report import write_report

        index = write_report(suite, record, Path(report), failures_only=failures_only)
        print(f"report: {index}")
    return suite
