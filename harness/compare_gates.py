"""The gates of `tracer compare`: the built-in ones, and the ones a user chooses.

A gate bounds one figure (`FIGURES`) from one side: ``ssim>=0.98``,
``flip<=0.05``. The built-in gates are the fixed limits of `harness.gates`
(SSIM >= 0.999, Delta E mean <= 0.05, p99 <= 1.0). A user's gates come, in this
order, from a TOML file (``--gates FILE``), the shorthand options (``--ssim-min``,
``--de-mean-max``, ``--de-p99-max``, ``--flip-max``) and ``--gate FIGURE<=X`` /
``--gate FIGURE>=X``; each replaces an earlier gate on the same figure and side,
and adds to the others. ``--no-default-gates`` (or ``defaults = false`` in the
file) starts from none.

The TOML file holds one table:

    [gate]
    ssim_min = 0.98        # FIGURE_min: the figure at least this
    flip_max = 0.05        # FIGURE_max: the figure at most this
    defaults = false       # optional: drop the built-in gates

which are the names a scene's ``[gate]`` table uses for its limits.
"""

from __future__ import annotations

import difflib
import math
import re
from dataclasses import dataclass
from pathlib import Path

from tracer.regular_file import InputFileError, read_bounded
from tracer.toml_bounds import parse_bounded_toml

from .errors import UsageError
from .gates import DEFAULT_DELTA_E_MEAN_MAX, DEFAULT_DELTA_E_P99_MAX, DEFAULT_SSIM_MIN

# Every figure `tracer compare` reports, in the order it prints them, with its label.
FIGURES = {
    "ssim": "SSIM",
    "delta_e_mean": "Delta E mean",
    "delta_e_p99": "Delta E p99",
    "delta_e_max": "Delta E max",
    "flip": "FLIP mean",
    "flip_p99": "FLIP p99",
    "abs_error_mean": "|A-B| mean",
    "abs_error_max": "|A-B| max",
}
# The shorthand options and the gate each sets (the and the scene format's names).
SHORTHANDS = {
    "ssim_min": ("ssim", ">="),
    "de_mean_max": ("delta_e_mean", "<="),
    "de_p99_max": ("delta_e_p99", "<="),
    "flip_max": ("flip", "<="),
}
# Bytes of a gates file: a few lines; this bounds what tomllib is handed.
MAX_GATES_FILE_BYTES = 64 * 1024

_EXPRESSION = re.compile(r"^\s*([A-Za-z0-9_]+)\s*(<=|>=)\s*(\S+)\s*$")


@dataclass(frozen=True)
class Gate:
    """One bound on one figure, and where it came from."""

    figure: str
    op: str  # "<=" or ">="
    limit: float
    source: str  # "default", an option, or a file

    def holds(self, value: float) -> bool:
        """Whether `value` meets the gate (NaN never does)."""
        return value <= self.limit if self.op == "<=" else value >= self.limit

    def text(self) -> str:
        return f"{self.figure} {self.op} {self.limit:g}"

    def as_dict(self, value: float) -> dict:
        value = None if math.isnan(value) else value
        passed = value is not None and self.holds(value)
        return {"figure": self.figure, "op": self.op, "limit": self.limit,
                "source": self.source, "value": value, "passed": passed}  # fmt: skip


def default_gates() -> list[Gate]:
    """The built-in gates: `harness.gates`' fixed limits."""
    return [
        Gate("ssim", ">=", DEFAULT_SSIM_MIN, "default"),
        Gate("delta_e_mean", "<=", DEFAULT_DELTA_E_MEAN_MAX, "default"),
        Gate("delta_e_p99", "<=", DEFAULT_DELTA_E_P99_MAX, "default"),
    ]


def _did_you_mean(name: str, names) -> str:
    close = difflib.get_close_matches(name, list(names), n=1)
    return f"; did you mean '{close[0]}'?" if close else ""


def _figure(name: str, where: str) -> str:
    if name not in FIGURES:
        known = ", ".join(FIGURES)
        raise UsageError(f"{where}: unknown figure '{name}'{_did_you_mean(name, FIGURES)}"
                         f" (figures: {known})")  # fmt: skip
    return name


def _limit(value, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise UsageError(f"{where}: expected a number, got {value!r}")
    try:
        x = float(value)  # an integer past float's range raises OverflowError
    except OverflowError:
        raise UsageError(f"{where}: expected a finite number, got an integer too large") from None
    if not math.isfinite(x):
        raise UsageError(f"{where}: expected a finite number, got {value}")
    return x


def parse_gate(text: str, option: str = "--gate") -> Gate:
    """``FIGURE<=X`` or ``FIGURE>=X`` as a Gate; UsageError naming the option otherwise."""
    where = f"{option} {text!r}"
    match = _EXPRESSION.match(text)
    if match is None:
        raise UsageError(f"{where}: expected FIGURE<=NUMBER or FIGURE>=NUMBER")
    name, op, number = match.groups()
    try:
        value = float(number)
    except ValueError:
        raise UsageError(f"{where}: expected a number after {op}, got {number!r}") from None
    return Gate(_figure(name, where), op, _limit(value, where), option)


def shorthand_gate(name: str, value: float) -> Gate:
    """The gate of a shorthand option (`SHORTHANDS`), e.g. ``--ssim-min 0.98``."""
    figure, op = SHORTHANDS[name]
    option = "--" + name.replace("_", "-")
    return Gate(figure, op, _limit(value, option), option)


def _file_gate(key: str, value, path: Path) -> Gate:
    where = f"{path}: gate"
    for suffix, op in (("_min", ">="), ("_max", "<=")):
        figure = key.removesuffix(suffix)
        if key.endswith(suffix) and figure in FIGURES:
            return Gate(figure, op, _limit(value, f"{where}.{key}"), str(path))
    keys = [f + s for f in FIGURES for s in ("_min", "_max")] + ["defaults"]
    raise UsageError(
        f"{where}.{key}: unknown key{_did_you_mean(key, keys)} (FIGURE_min or FIGURE_max,"
        f" with FIGURE one of {', '.join(FIGURES)}; or defaults)"
    )


def read_gate_file(path: str | Path) -> tuple[list[Gate], bool]:
    """The gates of a TOML gates file, and whether the built-in gates stay."""
    path = Path(path)
    try:
        table = parse_bounded_toml(read_bounded(path, MAX_GATES_FILE_BYTES).decode("utf-8"))
    except InputFileError as err:
        raise UsageError(f"{path}: {err}") from None
    except (UnicodeDecodeError, ValueError) as err:
        raise UsageError(f"{path}: not a gates file ({' '.join(str(err).split())})") from None
    extra = sorted(set(table) - {"gate"})
    if extra or not isinstance(table.get("gate"), dict):
        what = f"unknown key '{extra[0]}'" if extra else "no [gate] table"
        raise UsageError(f"{path}: {what}; a gates file holds one [gate] table")
    gates, defaults = [], True
    for key, value in table["gate"].items():
        if key == "defaults":
            if not isinstance(value, bool):
                raise UsageError(f"{path}: gate.defaults: expected true or false, got {value!r}")
            defaults = value
        else:
            gates.append(_file_gate(key, value, path))
    return gates, defaults


def combine(gates: list[Gate], defaults: bool = True) -> list[Gate]:
    """The gates in force: the built-in ones (when `defaults`), each replaced by a later
    gate on the same figure and side; the figures' order kept."""
    chosen: dict[tuple[str, str], Gate] = {}
    for gate in [*(default_gates() if defaults else []), *gates]:
        chosen[(gate.figure, gate.op)] = gate
    order = list(FIGURES)
    return sorted(chosen.values(), key=lambda g: (order.index(g.figure), g.op))
