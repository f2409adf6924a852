"""The report's data model: plain data classes, separate from the HTML template."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class MetricRow:
    """One line of a scene's metrics table: the image or one feature's mask."""

    name: str
    passed: bool
    pixels: int
    ssim: float | None
    delta_e_mean: float | None
    delta_e_p99: float | None
    delta_e_max: float | None
    flip: float | None = None  # mean LDR-FLIP
    failures: tuple[str, ...] = ()


@dataclass(frozen=True)
class ScenePage:
    id: str  # unique and stable (harness.scene_ids): HTML id, permalink, image names
    path: str
    title: str
    description: str
    features: tuple[str, ...]
    passed: bool
    failures: tuple[str, ...]
    warnings: tuple[str, ...]
    gate: dict
    rows: tuple[MetricRow, ...]
    images: dict[str, str]  # role -> relative path of a PNG
    size: tuple[int, int]  # width, height of the renders in pixels
    worst_region: tuple[int, int, int, int]  # x, y, width, height in pixels
    tracer_seconds: float
    reference_seconds: float
    reference_cached: bool
    spp: int
    reference_spp: int
    worst_delta_e: float

    @property
    def search_text(self) -> str:
        return " ".join([self.id, self.title, *self.features]).lower()


@dataclass(frozen=True)
class MatrixCell:
    verdict: str  # "pass", "fail" or "" where the scene does not declare the feature
    worst: str  # the worst metric, as text


@dataclass(frozen=True)
class Report:
    created: str
    passed: int
    failed: int
    seconds: float
    environment: dict
    faults: tuple[str, ...]
    tone_mapping: str
    features: tuple[str, ...]
    matrix: dict[str, dict[str, MatrixCell]]  # feature -> scene id -> cell
    feature_passed: dict[str, bool]
    scenes: tuple[ScenePage, ...]
    failures_only: bool
    colour_bar: str
    delta_e_scale_max: float
    ssim_scale_min: float
    flip_ppd: float  # FLIP's viewing condition, pixels per degree
    # The other inputs, each None when not run (no file named; `harness.report_inputs`).
    bench: list[dict] | None = None  # per bench scene: plot (harness.plots) and headlines
    bench_specialisations: list[dict] | None = None  # on/off timings
    bench_history: list[dict] | None = None  # per machine and scene: plot over commits
    hard_cases: dict | None = None  # the hard-case table (harness.hardcases JSON)
    mutation: dict | None = None  # the mutation run (harness.mutation JSON)
