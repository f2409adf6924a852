"""The version and commit a result is stamped with, recorded when the wheel was built.

Building a wheel writes `harness/_build.json` (CMakeLists.txt): the project's
version and the commit of the checkout it was built from (null when the source
was no git checkout of its own, as an unpacked sdist). An installed package
reads only that file, never `git` where the package lies: a virtual environment
inside someone else's repository would otherwise stamp that repository's commit.
Run from the project's own checkout (`harness.suite.in_checkout`), the commit is
the checkout's HEAD, asked of git in that folder only.
"""

from __future__ import annotations

import json
import subprocess
from functools import cache
from pathlib import Path

from .suite import CHECKOUT, in_checkout

BUILD_FILE = Path(__file__).resolve().parent / "_build.json"
# git answers in milliseconds; a hung one (a network file system) must not hold a run.
GIT_TIMEOUT_SECONDS = 5


def _checkout_commit() -> str | None:
    """HEAD of the project's checkout, when git's top level is that checkout itself."""

    def git(*args: str) -> str:
        out = subprocess.run(
            ["git", "-C", str(CHECKOUT), *args],
            capture_output=True,
            text=True,
            timeout=GIT_TIMEOUT_SECONDS,
        )
        return out.stdout.strip()

    try:
        top = git("rev-parse", "--show-toplevel")
        if not top or Path(top).resolve() != CHECKOUT.resolve():
            return None
        return git("rev-parse", "--short", "HEAD") or None
    except (OSError, subprocess.SubprocessError):
        return None


def _built() -> dict | None:
    try:
        record = json.loads(BUILD_FILE.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return record if isinstance(record, dict) else None


@cache
def build_commit() -> str | None:
    """The commit this code was built from: the build's record, else the checkout's HEAD."""
    record = _built()
    if record is not None:
        commit = record.get("commit")
        return commit if isinstance(commit, str) and commit else None
    return _checkout_commit() if in_checkout() else None
