"""What the CLI maps to exit statuses besides success: user errors and stops.

User errors (this module's `UsageError`, `tracer.SceneError`) become one line
and exit status 2. A termination signal becomes `Terminated`, an exception
raised in the main thread, so that every `finally` and context manager on the
way out runs (temporary files removed, workers stopped) as for any error; a
second stop signal during that cleanup ends the process at once (`stop`).
"""

from __future__ import annotations

import os
import signal
import sys
import threading
from collections.abc import Iterator, Sequence
from contextlib import contextmanager

# The signals that end a command with 128 + their number after cleaning up.
# (SIGINT is Python's own KeyboardInterrupt, exit status 130.)
TERMINATING_SIGNALS = (signal.SIGTERM, signal.SIGHUP)
STOP_SIGNALS = (signal.SIGINT, *TERMINATING_SIGNALS)


class UsageError(ValueError):
    """Bad arguments or input that is not a scene file (those raise tracer.SceneError).

    The message is kept to one line: control characters in it are quoted (`one_line`).
    """

    def __init__(self, message: str) -> None:
        from tracer.errors import one_line  # here: importing tracer loads numpy and the core

        super().__init__(one_line(str(message)))


class BadInputs(UsageError):
    """Several inputs refused at once (every scene of a run is checked before any renders)."""

    def __init__(self, errors: Sequence[Exception]) -> None:
        super().__init__("\n".join(str(e) for e in errors))
        self.errors = tuple(errors)


class Terminated(BaseException):
    """A termination signal arrived; `exit_status` is the shell's 128 + its number.

    A BaseException, as KeyboardInterrupt: `except Exception` must not swallow it.
    """

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum

    @property
    def exit_status(self) -> int:
        return 128 + self.signum


# The exit status of the first stop signal this process received (None: none yet).
_stop_status: int | None = None


def stop(signum: int) -> None:
    """A stop signal arrived: the first raises, a later one ends the process at once.

    The first SIGINT raises KeyboardInterrupt and the first SIGTERM or SIGHUP
    `Terminated`, so that the cleanup on the way out runs. A second signal
    during that cleanup (a second Ctrl-C) must not raise inside it, where it
    would escape as a traceback: the temporaries this process holds are
    removed and it exits at once, silently, with the first signal's status.
    """
    global _stop_status
    if _stop_status is not None:
        _leave_now(_stop_status)
    _stop_status = 128 + signum
    if signum == signal.SIGINT:
        raise KeyboardInterrupt
    raise Terminated(signum)


def _leave_now(status: int) -> None:
    atomic = sys.modules.get("tracer.atomic")
    remove = getattr(atomic, "remove_live_temporaries", None)
    try:
        if remove is not None:
            remove()
        sys.stdout.flush()
        sys.stderr.flush()
    except (OSError, ValueError):
        pass  # a closed or broken stream: leave all the same
    os._exit(status)


def _on_stop(signum: int, _frame: object) -> None:
    stop(signum)


def raise_on_termination() -> None:
    """From now on SIGINT, SIGTERM and SIGHUP go through `stop` in the main thread."""
    for signum in STOP_SIGNALS:
        signal.signal(signum, _on_stop)


@contextmanager
def terminations_raise() -> Iterator[None]:
    """`raise_on_termination` for the block, the previous handlers restored after it.

    After a stop they are not restored: the process is on its way out, and a
    further signal (during the interpreter's own teardown) ends it at once.
    Outside the main thread (where Python cannot set handlers) it does nothing.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {s: signal.getsignal(s) for s in STOP_SIGNALS}
    raise_on_termination()
    try:
        yield
    finally:
        if _stop_status is None:
            for signum, handler in previous.items():
                signal.signal(signum, handler)
