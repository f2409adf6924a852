"""The hard-case records, measured once per test session without Mitsuba."""

from __future__ import annotations

import pytest

from harness.hardcases import CASES, run_all
from harness.hardcases.record import CaseRecord


def case_id(case) -> str:
    """A readable pytest id for a registry entry: the family and its parameter."""
    func = getattr(case, "func", case)
    args = "-".join(f"{a:g}" if isinstance(a, float) else str(a) for a in getattr(case, "args", ()))
    return f"{func.__name__}-{args}" if args else func.__name__


@pytest.fixture(scope="session")
def records() -> dict[str, CaseRecord]:
    """Every case's record by name (Mitsuba skipped: its column is None)."""
    return {r.name: r for r in run_all(mitsuba=False, cases=CASES).records}
