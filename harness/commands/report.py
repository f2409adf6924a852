"""`tracer report STORE... -o DIR`: the HTML report of results stores alone, shards merged."""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from pathlib import Path

from tracer.atomic import quote

from ..conform import SceneResult, SuiteResult
from ..errors import UsageError
from ..output_dir import claim_folder
from ..results import conform_record
from ..results_store import ResultsStore

log = logging.getLogger("tracer.report")


def _stored(paths: Sequence[str | Path]) -> tuple[list[SceneResult], dict]:
    """Every stored scene of the stores, one per scene path, in path order, and the
    environment of the first. A scene stored by several runs (it changed, or another
    commit judged it) is reported as the newest of them, and said so."""
    found: dict[str, list[tuple[float, str, Path, SceneResult, dict]]] = {}
    for path in paths:
        store = ResultsStore.read(path)
        for key in store.keys():
            result, env = store.get(key)
            entry = (store.written(key), key, Path(path), result, env)
            found.setdefault(result.path, []).append(entry)
    if not found:
        raise UsageError(f"no stored scene results in {', '.join(quote(p) for p in paths)}")
    chosen = []
    for scene in sorted(found):
        runs = sorted(found[scene], key=lambda e: e[0])
        if len({e[1] for e in runs}) > 1:
            log.warning(
                f"{quote(scene)}: {len(runs)} stored runs; reporting the newest"
                f" ({quote(runs[-1][2])}, entry {runs[-1][1]})"
            )
        chosen.append(runs[-1])
    return [e[3] for e in chosen], chosen[0][4]


def _seconds(results: Sequence[SceneResult]) -> float:
    times = (s.tracer_seconds + s.reference_seconds for s in results)
    return sum(t for t in times if math.isfinite(t))


def run_report(
    stores: Sequence[str | Path], output: str | Path, failures_only: bool = False
) -> SuiteResult:
    """Merge the stores' results into one suite and write its report into `output`."""
    folder = claim_folder(output, "-o")  # before anything is read: a bad folder fails first
    results, env = _stored(stores)
    faults = {s.faults for s in results}
    if len(faults) > 1:
        raise UsageError("the stores mix runs with different planted faults: report them apart")
    suite = SuiteResult(results, _seconds(results), faults.pop())
    record = {**conform_record(suite), "environment": env}
    from ..report import write_report

    index = write_report(suite, record, folder, failures_only)
    counts = record["counts"]
    print(
        f"{counts['scenes']} scenes from {len(stores)} stores: {counts['passed']} passed,"
        f" {counts['failed']} failed"
    )
    print(f"report: {quote(index)}")
    return suite
