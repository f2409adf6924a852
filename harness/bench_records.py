"""The bench's records: one configuration's run, one scene's bench, and its JSON form."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

from .bench_analysis import derived

# The converged reference: Mitsuba's stratified sampler at this spp (DESIGN: 4096 or more).
REFERENCE_SPP = 4096


@dataclass(frozen=True)
class Run:
    """One configuration at one spp: times and errors against the converged reference."""

    renderer: str  # a name of `harness.bench_renderers.RENDERERS`
    spp: int
    mean_spp: float
    seconds: float  # warm: the median of the timed runs
    seconds_all: tuple[float, ...]
    compile_seconds: float | None  # Mitsuba's JIT compilation, in the warm-up
    delta_e_mean: float
    delta_e_p99: float
    ssim: float
    rays: int | None  # traced rays, where the renderer counts them

    @property
    def msamples_per_second(self) -> float:
        return self.mean_spp * self.pixels / self.seconds / 1e6 if self.seconds else math.nan

    pixels: int = 0


@dataclass
class SceneBench:
    path: str
    title: str
    width: int
    height: int
    has_reflection: bool
    runs: list[Run] = field(default_factory=list)
    process_seconds: dict[str, float] = field(default_factory=dict)
    thread_seconds: dict[str, float] = field(default_factory=dict)
    dispatch_seconds: dict[str, float] = field(default_factory=dict)
    numerics: dict[str, dict[str, float]] = field(default_factory=dict)
    reference_seconds: float = 0.0
    reference_spp: int = REFERENCE_SPP


def bench_record_scene(bench: SceneBench) -> dict:
    runs = [{**asdict(r), "msamples_per_second": r.msamples_per_second} for r in bench.runs]
    return {
        "path": bench.path,
        "title": bench.title,
        "size": [bench.width, bench.height],
        "has_reflection": bench.has_reflection,
        "reference_spp": bench.reference_spp,
        "reference_seconds": bench.reference_seconds,
        "runs": runs,
        "process_seconds": bench.process_seconds,
        "thread_seconds": bench.thread_seconds,
        "dispatch_seconds": bench.dispatch_seconds,
        "numerics": bench.numerics,
        "derived": derived(bench),
    }
