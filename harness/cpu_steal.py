"""How much CPU time a virtual machine's host took away during a run (Linux's
"steal" in /proc/stat): a timing taken on a shared machine says it beside itself."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

_STAT = Path("/proc/stat")


@dataclass(frozen=True)
class CpuTicks:
    total: int
    steal: int


def cpu_ticks() -> CpuTicks | None:
    """All CPUs' ticks so far and the stolen ones; None where /proc/stat is absent."""
    try:
        fields = _STAT.read_text().splitlines()[0].split()
    except OSError:
        return None
    # cpu user nice system idle iowait irq softirq steal [guest guest_nice]
    ticks = [int(x) for x in fields[1:9]]
    return CpuTicks(sum(ticks), ticks[7])


def steal_fraction(start: CpuTicks | None, end: CpuTicks | None = None) -> float | None:
    """The stolen share of all CPU ticks between two readings (end: now)."""
    end = end or cpu_ticks()
    if start is None or end is None or end.total <= start.total:
        return None
    return (end.steal - start.steal) / (end.total - start.total)
