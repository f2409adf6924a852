"""What the CLI maps to exit statuses besides success: user errors and stops.

User errors (this module's `UsageError`, `tracer.SceneError`) become one line
and exit status 2. A termination signal becomes `Terminated`, an exception
raised in the main thread, so that every `finally` and context manager on the
way out runs (temporary files removed, workers stopped) as for any error.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator, Sequence
from contextlib import contextmanager

# The signals that end a command with 128 + their number after cleaning up.
# (SIGINT is Python's own KeyboardInterrupt, exit status 130.)
TERMINATING_SIGNALS = (signal.SIGTERM, signal.SIGHUP)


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


def _raise_terminated(signum: int, _frame: object) -> None:
    raise Terminated(signum)


def raise_on_termination() -> None:
    """From now on SIGTERM and SIGHUP raise `Terminated` in the main thread."""
    for signum in TERMINATING_SIGNALS:
        signal.signal(signum, _raise_terminated)


@contextmanager
def terminations_raise() -> Iterator[None]:
    """`raise_on_termination` for the block, the previous handlers restored after it.

    Outside the main thread (where Python cannot set handlers) it does nothing.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {s: signal.getsignal(s) for s in TERMINATING_SIGNALS}
    raise_on_termination()
    try:
        yield
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)
