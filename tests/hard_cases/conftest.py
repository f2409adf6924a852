"""The hard-case records, measured once per test session (with Mitsuba where it runs)."""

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
    """Every case, with the Mitsuba column where Mitsuba is installed and its variant
    loads (else without it: `Run.variant` is None and the column None)."""
    if importlib.util.find_spec("mitsuba") is not None:
        try:
            return run_all(mitsuba=True, cases=CASES)
        except Exception:  # no usable LLVM: the variant refuses; the column is skipped
            pass
    return run_all(mitsuba=False, cases=CASES)


@pytest.fixture(scope="session")
def records(run) -> dict[str, CaseRecord]:
    """Every case's record by name."""
    return {r.name: r for r in run.records}
