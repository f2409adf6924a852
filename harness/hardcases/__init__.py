"""The hard-case suite: numerically hard rays, ground truth, and who gets them right.

One module per case family (`spheres`, `mirrors`, `self_shadow`, `closed_mesh`,
`triangles`, `planes`, `cylinders`, `near_light`, `reintersect`); each case
returns a `CaseRecord` with the tracer's figure ("robust"), the tutorial
algorithm's ("tutorial", and "tutorial-skip-self" / "robust-epsilon" where
spawned rays matter) and Mitsuba's, on the same float32-exact rays.
`registry.run_all` measures them all, `table` writes the JSON, and
`gates.check` holds every column of every case to its entry in `expected`.

>>> from harness.hardcases import run_all  # doctest: +SKIP
>>> run = run_all(mitsuba=False)  # doctest: +SKIP
"""

from .record import CaseRecord
from .registry import CASES, Run, run_all
from .table import format_table, table_record, write_table

__all__ = ["CASES", "CaseRecord", "Run", "format_table", "run_all", "table_record", "write_table"]
