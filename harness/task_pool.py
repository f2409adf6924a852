"""Tasks in spawned worker processes, in order, surviving a worker that dies.

A worker that ends abruptly (a segfault in a render, the kernel's OOM killer, an
`os._exit` in a library) breaks a `ProcessPoolExecutor`: every task not yet
finished then fails with `BrokenProcessPool`, whatever it was. Here such tasks
go on: the first unfinished one (the likeliest culprit: it started first) runs
again alone in a fresh pool, and only if its worker dies there too is it
reported as crashed; the rest resume in a new pool. Each break settles at least
one task, so a run ends after at most one restart per task, and one crashing
scene costs the others nothing but a restart.
"""

from __future__ import annotations

import multiprocessing
import os
from collections.abc import Callable, Sequence
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from .workers import run_in_worker, start_worker, stop_workers

# What a task whose worker died twice (once among others, once alone) gives.
CRASH_REASON = "internal error: its worker process ended abruptly, twice (once alone)"


def _pool(jobs: int) -> ProcessPoolExecutor:
    return ProcessPoolExecutor(
        max_workers=jobs,
        mp_context=multiprocessing.get_context("spawn"),
        initializer=start_worker,
        initargs=(os.getpid(),),
    )


def _outcome(future: Future) -> tuple[bool, Any]:
    """(True, result), or (False, None) where the pool broke before the task finished."""
    try:
        return True, future.result()
    except BrokenProcessPool:
        return False, None


def _run_round(
    fn: Callable[[Any], Any],
    tasks: Sequence[Any],
    indices: list[int],
    jobs: int,
    emit: Callable[[int, Any], None],
) -> list[int]:
    """Run the tasks at `indices` in one pool; emit each finished one; those left unfinished."""
    pool = _pool(jobs)
    try:
        futures = [pool.submit(run_in_worker, fn, tasks[i]) for i in indices]
        unfinished = []
        for i, f in zip(indices, futures, strict=True):
            finished, result = _outcome(f)
            if finished:
                emit(i, result)
            else:
                unfinished.append(i)
    except BaseException:
        stop_workers(pool)
        raise
    if unfinished:
        stop_workers(pool)  # a broken pool's survivors are ended, not waited for
    else:
        pool.shutdown()
    return unfinished


def run_tasks(
    fn: Callable[[Any], Any],
    tasks: Sequence[Any],
    jobs: int,
    on_outcome: Callable[[Any], None],
    on_crash: Callable[[Any], Any],
) -> None:
    """`on_outcome(fn(t))` for each task in order, `fn` in `jobs` spawned workers.

    A task whose worker dies once among others and again alone gives
    `on_outcome(on_crash(t))` instead. On any exception or stop here (Ctrl-C) the
    workers are stopped too (`harness.workers`).
    """
    done: dict[int, Any] = {}
    cursor = 0

    def emit(index: int, result: Any) -> None:
        nonlocal cursor
        done[index] = result
        while cursor in done:
            on_outcome(done.pop(cursor))
            cursor += 1

    pending = list(range(len(tasks)))
    while pending:
        left = _run_round(fn, tasks, pending, jobs, emit)
        if not left:
            return
        suspect, *rest = left
        if _run_round(fn, tasks, [suspect], 1, emit):
            emit(suspect, on_crash(tasks[suspect]))
        pending = rest
