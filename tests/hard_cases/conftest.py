"""The hard-case records, measured once per test session (with Mitsuba where installed)."""

from __future__ import annotations

import importlib.util

import pytest

from harness.hardcases import CASES, Run, run_all
from harness.hardcases.record import CaseRecord


def case_id(case) -> str:
    """A readable pytest id for a registry entry: the family and its parameter."""
    func = getattr(case, "func", case)
    values = [*getattr(case, "args", ()), *getattr(case, "keywords", {}).values()]
    args = "-".join(f"{a:g}" if isinstance(a, float) else str(a) for a in values)
    return f"{func.__name__}-{args}" if args else func.__name__


@pytest.fixture(scope="session")
def run() -> Run:
    """Every case, with the Mitsuba column where Mitsuba is installed (else without it:
    `Run.variant` is None and the column None). Installed but failing, as where CI
    requires LLVM and it does not work (`reference.variant`), is an error, never a
    skip: CI fails rather than fall back."""
    return run_all(mitsuba=importlib.util.find_spec("mitsuba") is not None, cases=CASES)


@pytest.fixture(scope="session")
def records(run) -> dict[str, CaseRecord]:
    """Every case's record by name."""
    return {r.name: r for r in run.records}
