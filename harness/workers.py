"""Worker processes that stop with their parent: on Ctrl-C, a signal, or its death.

`tracer conform -j N` runs scenes in spawned processes. A signal sent to the
parent's pid alone (`kill -INT`, as CI sends it) never reaches them, and the pool
waits for the renders under way on its way out: minutes. So the parent, on any
exception or stop, cancels what has not started, sends each worker SIGTERM,
and kills those still alive after `WORKER_STOP_SECONDS`. A worker turns
SIGTERM, SIGHUP and SIGINT into an exception while it runs a task (the render
stops within a pixel, temporary files go) and then leaves with `os._exit`; idle,
or at a second signal during that cleanup, it leaves at once. A worker whose
parent died (SIGKILL) leaves too.
"""

from __future__ import annotations

import os
import signal
import sys
import threading
import time
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from typing import Any

from .errors import Terminated, stop

# How long stopped workers may take to clean up before they are killed: a
# render stops within a pixel, and a Mitsuba pass is abandoned, not waited for.
WORKER_STOP_SECONDS = 1.0
# How often a worker checks that its parent still lives.
PARENT_POLL_SECONDS = 0.5
_STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)
# Whether this worker is running a task (signals raise) or idle (signals exit).
_busy = False


def _on_signal(signum: int, _frame: object) -> None:
    if not _busy:
        os._exit(128 + signum)
    stop(signum)  # raises; a second signal during the cleanup leaves at once


def _watch_parent(parent_pid: int) -> None:
    while os.getppid() == parent_pid:
        time.sleep(PARENT_POLL_SECONDS)
    os._exit(128 + signal.SIGHUP)  # as a terminal's hang-up: nobody is left to report to


def start_worker(parent_pid: int) -> None:
    """A worker's initializer: signals stop it, and so does its parent's death."""
    for signum in _STOP_SIGNALS:
        signal.signal(signum, _on_signal)
    threading.Thread(target=_watch_parent, args=(parent_pid,), daemon=True).start()


def run_in_worker(fn: Callable[[Any], Any], arg: Any) -> Any:
    """`fn(arg)` in a worker; a stop ends the process after the exception's cleanup.

    `os._exit`, not a return: the pool would hand the worker its next task, and a
    Mitsuba pass abandoned on a thread must not meet the interpreter's teardown.
    """
    global _busy
    _busy = True
    try:
        return fn(arg)
    except (KeyboardInterrupt, Terminated) as stopped:
        status = stopped.exit_status if isinstance(stopped, Terminated) else 128 + signal.SIGINT
        _remove_temporaries()
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(status)
    finally:
        _busy = False


def _remove_temporaries() -> None:
    atomic = sys.modules.get("tracer.atomic")
    remove = getattr(atomic, "remove_live_temporaries", None)
    if remove is not None:
        remove()


def stop_workers(pool: ProcessPoolExecutor) -> None:
    """Cancel the pool's pending tasks and end its workers: SIGTERM, then SIGKILL."""
    import multiprocessing

    # The pool's workers are this process's multiprocessing children (the
    # resource tracker is not a Process and ends by itself once we do).
    workers = multiprocessing.active_children()
    pool.shutdown(wait=False, cancel_futures=True)
    for w in workers:
        w.terminate()
    deadline = time.monotonic() + WORKER_STOP_SECONDS
    for w in workers:
        w.join(max(0.0, deadline - time.monotonic()))
    for w in workers:
        if w.is_alive():
            w.kill()
            w.join(WORKER_STOP_SECONDS)
