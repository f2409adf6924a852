"""The gates of the hard-case table: every column of every case against its expected figure.

`expected.EXPECTED` holds, for each case and each column of `record.COLUMNS`,
an `Expect`: a closed range [lo, hi] the figure must lie in (lo == hi: exactly
that figure), or "no figure" (the column has no such algorithm, or the case
does not run it). `check` lists every figure outside its range, so a change in
any numerics mode, or in the Mitsuba the table was measured with, fails.

>>> from harness.hardcases.gates import check  # doctest: +SKIP
>>> check(run)  # ["far-sphere-1e4 [tutorial] = 54.1 ..."] or []  # doctest: +SKIP
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .record import COLUMNS, MITSUBA, CaseRecord
from .registry import Run


@dataclass(frozen=True)
class Expect:
    """What one column of one case must show: a figure in [lo, hi], or none (lo is None)."""

    lo: float | None
    hi: float | None
    reason: str

    def admits(self, figure: float | None) -> bool:
        """Whether `figure` is what this entry expects (NaN never is)."""
        if self.lo is None or self.hi is None:
            return figure is None
        return figure is not None and self.lo <= figure <= self.hi

    def describe(self) -> str:
        """The expectation in words: "no figure", "exactly 3", "in [0, 1e-08]"."""
        if self.lo is None:
            return "no figure"
        if self.lo == self.hi:
            return f"exactly {self.lo!r}"
        return f"in [{self.lo!r}, {self.hi!r}]"


def exactly(value: float, reason: str) -> Expect:
    """The figure must be `value` itself."""
    return Expect(float(value), float(value), reason)


def no_figure(reason: str) -> Expect:
    """The column must have no figure."""
    return Expect(None, None, reason)


# The tracer's own column: at most the tolerance its case states (`CaseRecord.tolerance`,
# derived from the model in the case's module, with its reason; zero where the truth is exact).
WITHIN_CASE_TOLERANCE = Expect(0.0, math.nan, "the case's own tolerance (CaseRecord.tolerance)")


def expect_for(record: CaseRecord, expect: Expect) -> Expect:
    """`expect` with the case's own tolerance filled in where it stands for it."""
    if expect is WITHIN_CASE_TOLERANCE:
        return Expect(0.0, record.tolerance, record.tolerance_reason)
    return expect


def _figure(value: float | None) -> str:
    return "none" if value is None else repr(value)


def check_record(
    record: CaseRecord, expected: dict[str, Expect] | None, columns=COLUMNS
) -> list[str]:
    """One line per column of `record` outside its expected range (empty when all hold)."""
    if expected is None:
        return [
            f"{record.name}: no expected figures (add the case to harness/hardcases/expected.py)"
        ]
    out = []
    for column in columns:
        expect = expect_for(record, expected[column])
        figure = record.figures.get(column)
        if not expect.admits(figure):
            out.append(
                f"{record.name} [{column}] = {_figure(figure)}, expected {expect.describe()}"
                f" ({expect.reason})"
            )
    return out


def check(run: Run) -> list[str]:
    """Every figure of `run` outside its expected range, one line each (empty: all pass).

    The Mitsuba column is checked only when the run measured it, and then also
    the version and variant it was measured with must be those of the table.
    """
    from .expected import EXPECTED, MITSUBA_MEASURED

    columns = COLUMNS if run.variant is not None else tuple(c for c in COLUMNS if c != MITSUBA)
    out = []
    if run.variant is not None and (run.mitsuba_version, run.variant) != MITSUBA_MEASURED:
        out.append(
            f"[{MITSUBA}] measured with Mitsuba {run.mitsuba_version} ({run.variant}); the "
            f"expected figures are of Mitsuba {MITSUBA_MEASURED[0]} ({MITSUBA_MEASURED[1]}): "
            "re-measure them and give the reason for every change"
        )
    for record in run.records:
        out += check_record(record, EXPECTED.get(record.name), columns)
    return out
