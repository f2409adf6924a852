"""`tracer conform`: the conformance suite, its table, its results and its report."""

from __future__ import annotations

import math
import os
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from traceback import format_exc

import tracer
from tracer.atomic import quote
from tracer.errors import OutputError
from tracer.outputs import refuse_inputs, scene_inputs
from tracer.render import RenderTimeout

from ..conform import (
    SCENE_TIMEOUT_SECONDS,
    SceneResult,
    SuiteResult,
    conform_scene,
    error_result,
    select_scenes,
)
from ..errors import BadInputs, UsageError
from ..github import SUMMARY_ENV, append_summary, print_annotations, summary_path
from ..junit import junit_xml
from ..output_dir import OutputFolder, claim_folder
from ..output_file import OutputFile, claim_file
from ..reproduce import reproduce_command
from ..results import conform_record, environment, write_json
from ..results_store import ResultsStore, scene_key
from ..scene_files import load_scene_file
from ..shards import select_shard
from ..suite import suite_dir
from ..task_pool import CRASH_REASON, run_tasks

# The names `--json` and `--junit` files carry in their folder's manifest.
JSON_WRITER = "tracer conform --json"
JUNIT_WRITER = "tracer conform --junit"


def _row(s: SceneResult) -> str:
    name = quote(Path(s.path).stem)
    if s.error is not None:
        return f"ERROR {name:28.28s} {s.error}"
    o = s.overall
    marks = " ".join(("+" if v.passed else "-") + f for f, v in s.verdicts.items())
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
        print(f"\n{quote(s.path)}:")
        for line in s.failures:
            print(f"  {line}")
        print(f"  reproduce: {reproduce_command(s)}")
    n, errors = len(suite.scenes), len(suite.errors)
    counts = f"{n - len(failed)} passed, {len(failed) - errors} failed"
    counts += f", {errors} could not be judged (ERROR)" if errors else ""
    print(f"\n{counts} ({suite.seconds:.1f} s)")
    if suite.faults:
        print(f"planted faults: {', '.join(suite.faults)} (a testing aid, not a real run)")


@dataclass(frozen=True)
class SceneFailure:
    """Why a scene could not be judged, and where it failed (None for a timeout)."""

    reason: str
    traceback: str | None = None


# (path, faults, refresh, variant, keep_images, allow_outside, timeout, parameters, refs)
Task = tuple


def _judge(task: Task) -> SceneResult | SceneFailure:
    """Conform one scene; an internal error or its time budget comes back as a SceneFailure."""
    path, faults, refresh, variant, keep, allow_outside, timeout, parameters, refs = task
    try:
        scene = load_scene_file(Path(path), allow_outside, parameters)
        return conform_scene(
            scene,
            faults=faults,
            refresh=refresh,
            variant=variant,
            keep_images=keep,
            timeout=timeout,
            refs=refs,
        )
    except RenderTimeout:
        return SceneFailure(f"ran past its time budget of {timeout:g} s (--scene-timeout)")
    except Exception as err:  # a bug of ours: recorded, and the suite goes on
        message = " ".join(str(err).split())
        return SceneFailure(f"internal error: {type(err).__name__}: {message}", format_exc())


def _run_serial(tasks: list[Task], on_outcome: Callable) -> None:
    for t in tasks:
        on_outcome(_judge(t))


def _crashed(_task: Task) -> SceneFailure:
    return SceneFailure(CRASH_REASON)


def _run_parallel(tasks: list[Task], jobs: int, on_outcome: Callable) -> None:
    """`jobs` spawned workers; a scene whose worker dies is retried alone (`harness.task_pool`)."""
    run_tasks(_judge, tasks, jobs, on_outcome, _crashed)


@dataclass(frozen=True)
class Outputs:
    """The outputs of a run, each checked before any scene renders (None: not asked for)."""

    folder: OutputFolder | None  # --report
    json_out: OutputFile | None  # --json, checked
    junit_out: OutputFile | None  # --junit, checked
    summary: Path | None  # $GITHUB_STEP_SUMMARY with --github


# Names the --report folder writes itself; --junit must not take one of them.
_REPORT_NAMES = ("index.html", "results.json", "images")


def _check_junit(junit: str | Path, json_path, folder: OutputFolder | None, inputs) -> None:
    refuse_inputs(junit, inputs, "--junit")
    if json_path and Path(junit).absolute() == Path(json_path).absolute():
        raise UsageError(f"--junit {quote(junit)}: is the --json file too")
    if folder is not None:
        relative = Path(os.path.relpath(Path(junit).absolute(), folder.path.absolute()))
        if relative.parts and relative.parts[0] in _REPORT_NAMES:
            raise UsageError(
                f"--junit {quote(junit)}: the --report folder writes {relative.parts[0]}"
            )


def _check_summary(path: Path, inputs) -> None:
    refuse_inputs(path, inputs, SUMMARY_ENV)
    target = path if path.exists() else path.parent
    if path.is_dir() or not os.access(target, os.W_OK):
        raise OutputError(f"{SUMMARY_ENV} {quote(path)}: cannot append to it")


def _claim_outputs(
    scenes: Sequence[tracer.Scene],
    report: str | Path | None,
    json_path: str | Path | None,
    junit: str | Path | None = None,
    github: bool = False,
) -> Outputs:
    """The report folder claimed and the file outputs checked, all against the inputs."""
    inputs = [f for s in scenes for f in scene_inputs(s)]
    folder = claim_folder(report, "--report") if report is not None else None
    json_out = junit_out = None
    if json_path:
        refuse_inputs(json_path, inputs, "--json")
        if folder is not None and Path(json_path).absolute().parent == folder.path.absolute():
            raise UsageError(f"--json {quote(json_path)}: the --report folder has its results.json")
        json_out = claim_file(json_path, "--json", JSON_WRITER, inputs)
    if junit:
        _check_junit(junit, json_path, folder, inputs)
        junit_out = claim_file(junit, "--junit", JUNIT_WRITER, inputs)
    summary = summary_path() if github else None
    if summary is not None:
        _check_summary(summary, inputs)
    return Outputs(folder, json_out, junit_out, summary)


def _check_refs(refs, scenes: Sequence[tracer.Scene], refresh: bool, variant) -> None:
    """Every scene's entry in the store `refs`, before any render; BadInputs naming each problem."""
    from ..conform import REFERENCE_SAMPLER, reference_halves
    from ..reference_store import ReferenceStore

    for option, given in (("--refresh", refresh), ("--variant", variant)):
        if given:
            raise UsageError(
                f"{option}: renders with Mitsuba; not with --refs (a stored reference)"
            )
    store = ReferenceStore(refs)
    problems = [store.check(s, reference_halves(s), REFERENCE_SAMPLER) for s in scenes]
    if any(problems):
        raise BadInputs([UsageError(p) for p in problems if p])


@dataclass
class StoredRun:
    """A run's results store: which scenes it holds already, and each new result put there
    (the parent then keeps only the stored copy, whose images stay on disk)."""

    store: ResultsStore
    keys: dict[str, str]  # scene path -> key

    @classmethod
    def open(cls, path, scenes: Sequence[tracer.Scene], faults, variant, refs) -> StoredRun:
        store = ResultsStore.open(path)
        return cls(store, {str(s.path): scene_key(s, faults, variant, refs) for s in scenes})

    def earlier(self) -> dict[str, SceneResult]:
        """Scene path -> its result, for the scenes the store holds under their key."""
        keys = self.keys.items()
        return {path: self.store.get(key)[0] for path, key in keys if self.store.has(key)}

    def put(self, scene: tracer.Scene, result: SceneResult) -> SceneResult:
        env = environment(result.mitsuba_version or None, result.reference_variant or None)
        return self.store.put(self.keys[str(scene.path)], result, env)


def _check_mitsuba_reads(scenes: Sequence[tracer.Scene], variant) -> None:
    """Every XML scene as Mitsuba reads it, before any render: a file our reader takes
    but Mitsuba refuses is bad input (`BadInputs` naming each), not an ERROR row."""
    files = [s for s in scenes if Path(s.path).suffix.lower() == ".xml"]
    if not files:
        return
    from reference.render import check_readable  # Mitsuba only where a file needs it

    refused = []
    for scene in files:
        try:
            check_readable(scene, variant)
        except tracer.SceneError as err:
            refused.append(err)
    if refused:
        raise BadInputs(refused)


def _scene_paths(scenes: Sequence[str | Path], suite: str | Path | None) -> list[str | Path]:
    """The scenes to select from: those named, else --suite DIR, else the packaged suite."""
    if suite is None:
        return list(scenes) or [suite_dir()]
    if scenes:
        raise UsageError("--suite: give scene files or --suite DIR, not both")
    if not Path(suite).is_dir():
        raise UsageError(f"--suite {quote(suite)}: no such folder")
    return [suite]


def _write_outputs(suite: SuiteResult, outputs: Outputs, json_path, junit, github: bool) -> dict:
    """The results JSON, JUnit and GitHub output of a finished run; returns the record."""
    record = conform_record(suite)
    if outputs.json_out is not None:
        write_json(record, outputs.json_out)
    if outputs.junit_out is not None:
        outputs.junit_out.write_bytes(junit_xml(suite))
    if github:
        print_annotations(suite)
        if outputs.summary is not None:
            append_summary(suite, outputs.summary)
    return record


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
    scene_timeout: float | None = SCENE_TIMEOUT_SECONDS,
    debug: bool = False,
    bench: str | Path | None = None,
    hard_cases: str | Path | None = None,
    mutation: str | Path | None = None,
    bench_history: str | Path | None = None,
    suite: str | Path | None = None,
    junit: str | Path | None = None,
    github: bool = False,
    parameters: dict[str, str] | None = None,
    refs: str | Path | None = None,
    shard: tuple[int, int] | None = None,
    store: str | Path | None = None,
) -> SuiteResult:
    """Run the suite over `scenes` (default: the folder `suite`, else the packaged suite,
    `harness.suite`), print the table, write results (`json_path`, `junit`, `github`).

    Every scene is loaded first (`BadInputs` names each refused one, nothing renders).
    A scene that fails with an internal error or runs past `scene_timeout` seconds is
    recorded as an error (`SceneResult.error`) and the others go on; with `debug`,
    the error's traceback is printed. `bench`, `hard_cases` and `mutation` name the files
    the report shows, `bench_history` a bench history folder (`harness.report_inputs`);
    they are checked before any scene renders.
    `parameters` are the ``-D`` values of the XML scenes. With `refs`, the references
    are read from that store (`harness.reference_store`), with no Mitsuba: every scene's
    entry is checked first, and a missing or stale one is refused (`BadInputs`). With
    `shard` (I, N), only that part of the selected scenes runs (`harness.shards`).
    """
    from ..report_inputs import read_report_inputs

    if jobs < 1:
        raise UsageError(f"-j: expected at least 1, got {jobs}")
    if scene_timeout is not None and not (math.isfinite(scene_timeout) and scene_timeout > 0):
        raise UsageError(f"--scene-timeout: expected a positive number, got {scene_timeout:g}")
    named = (
        ("--bench", bench),
        ("--hard-cases", hard_cases),
        ("--mutation", mutation),
        ("--bench-history", bench_history),
    )
    for option, value in named:
        if value is not None and report is None:
            raise UsageError(f"{option}: shown only in a report, give --report DIR too")
    inputs = read_report_inputs(bench, hard_cases, mutation, bench_history)
    try:
        selected = select_scenes(_scene_paths(scenes, suite), feature, allow_outside, parameters)
    except BadInputs:
        raise
    except ValueError as err:
        raise UsageError(str(err)) from None
    if not selected:
        raise UsageError("no scenes selected")
    if shard is not None:
        total = len(selected)
        selected = select_shard(selected, *shard)
        print(f"shard {shard[0]}/{shard[1]}: {len(selected)} of {total} scenes")
        if not selected:
            raise UsageError(f"--shard {shard[0]}/{shard[1]}: no scene of {total} falls in it")
    if refs is not None:
        _check_refs(refs, selected, refresh, variant)
    else:
        _check_mitsuba_reads(selected, variant)
    outputs = _claim_outputs(selected, report, json_path, junit, github)  # before any render
    folder = outputs.folder
    stored = StoredRun.open(store, selected, faults, variant, refs) if store else None
    keep = report is not None or stored is not None
    earlier = stored.earlier() if stored is not None else {}
    pending = [s for s in selected if str(s.path) not in earlier]
    tasks = [
        (
            s.path,
            tuple(faults),
            refresh,
            variant,
            keep,
            allow_outside,
            scene_timeout,
            dict(s.parameters),
            refs,
        )  # fmt: skip
        for s in pending
    ]
    start = time.perf_counter()
    results: list[SceneResult] = []

    def on_outcome(outcome: SceneResult | SceneFailure) -> None:
        scene = pending[len(results)]
        if isinstance(outcome, SceneFailure):
            if debug and outcome.traceback:
                print(outcome.traceback, file=sys.stderr, end="")
            outcome = error_result(scene, outcome.reason, faults, keep_images=keep)
        if stored is not None and outcome.error is None:  # an error is judged again next run
            outcome = stored.put(scene, outcome)
        results.append(outcome)
        print(_row(outcome), flush=True)

    if earlier:
        print(f"store {quote(store)}: {len(earlier)} scenes already judged there")
        for s in selected:
            if str(s.path) in earlier:
                print(_row(earlier[str(s.path)]) + "  (stored)", flush=True)
    if jobs == 1:
        _run_serial(tasks, on_outcome)
    else:
        _run_parallel(tasks, jobs, on_outcome)
    if earlier:  # the suite's order, stored results included
        fresh = {str(scene.path): r for scene, r in zip(pending, results, strict=True)}
        results = [fresh.get(str(s.path)) or earlier[str(s.path)] for s in selected]
    suite = SuiteResult(results, time.perf_counter() - start, tuple(faults))
    _print_summary(suite)
    record = _write_outputs(suite, outputs, json_path, junit, github)
    if folder is not None:
        from ..report import write_report

        index = write_report(suite, record, folder, failures_only, inputs)
        print(f"report: {quote(index)}")
    return suite
