"""One hard case's result: what was measured, against what truth, by whom.

| field              | meaning                                                        |
|--------------------|----------------------------------------------------------------|
| `name`             | case id, `family-parameter` (e.g. `far-sphere-1e4`)            |
| `setup`            | the scene and the rays, in one sentence                        |
| `truth`            | where the ground truth comes from                              |
| `metric`, `unit`   | what each figure counts, and its unit                          |
| `figures`          | renderer -> figure (`None`: the renderer has no such algorithm)|
| `tolerance`        | the tracer passes when its figure is at most this              |
| `tolerance_reason` | why the tolerance is what it is (zero: the truth is exact)     |
| `samples`          | rays with an unambiguous truth, each renderer's denominator    |
| `excluded`         | rays dropped because the truth was within a precision band     |
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

# The renderers of the table, in column order: the tracer's robust mode under
# its own name, then its textbook modes (`tracer.numerics`), then Mitsuba.
TRACER = "tracer"
TUTORIAL_MODES: tuple[str, ...] = ("tutorial", "tutorial-skip-self", "robust-epsilon")
MITSUBA = "mitsuba"
COLUMNS: tuple[str, ...] = (TRACER, *TUTORIAL_MODES, MITSUBA)
# Modes for cases that only intersect (no spawned ray): the offset policy cannot matter.
INTERSECT_MODES: tuple[str, ...] = (TRACER, "tutorial")
# Modes for cases whose rays spawn further rays: every offset policy.
SPAWN_MODES: tuple[str, ...] = (TRACER, *TUTORIAL_MODES)
# An exact truth: the tracer must get every ray right.
EXACT = 0.0
EXACT_REASON = "the truth is exact and far from every precision limit: no ray may be wrong"


def numerics_of(column: str) -> str:
    """The `numerics` argument of the tracer's queries for a table column."""
    return "robust" if column == TRACER else column


@dataclass(frozen=True)
class CaseRecord:
    """The figures of one hard case (see the module's table)."""

    name: str
    setup: str
    truth: str
    metric: str
    unit: str
    figures: dict[str, float | None]
    tolerance: float = EXACT
    tolerance_reason: str = EXACT_REASON
    samples: int = 0
    excluded: int = 0
    notes: tuple[str, ...] = field(default=())

    @property
    def tracer_passes(self) -> bool:
        """True when the tracer's figure is finite and within `tolerance`."""
        value = self.figures.get(TRACER)
        return value is not None and math.isfinite(value) and value <= self.tolerance

    def to_json(self) -> dict[str, Any]:
        """The record as the table's JSON object (non-finite figures become strings)."""
        return {
            "name": self.name,
            "setup": self.setup,
            "truth": self.truth,
            "metric": self.metric,
            "unit": self.unit,
            "figures": {k: _json_number(v) for k, v in self.figures.items()},
            "tolerance": self.tolerance,
            "tolerance_reason": self.tolerance_reason,
            "samples": self.samples,
            "excluded": self.excluded,
            "notes": list(self.notes),
            "tracer_passes": self.tracer_passes,
        }


def _json_number(value: float | None) -> float | str | None:
    if value is None or math.isfinite(value):
        return value
    return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")


def percent(wrong: int, total: int) -> float:
    """`wrong` as a percentage of `total` (0 when there is nothing to count)."""
    return 100.0 * wrong / total if total else 0.0


def per_million(wrong: int, total: int) -> float:
    """`wrong` per million of `total` (0 when there is nothing to count)."""
    return 1e6 * wrong / total if total else 0.0


def power_label(x: float) -> str:
    """A power of ten as a short label: 1e4, 1e-6 (other numbers as %g)."""
    k = round(math.log10(x)) if x > 0 else 0
    return f"1e{k}" if x > 0 and math.isclose(x, 10.0**k) else f"{x:g}"
