"""`tracer sweep --generate N`: a generated population through the conformance run."""

from __future__ import annotations

from pathlib import Path

from tracer.atomic import quote

from ..conform import SuiteResult
from ..errors import UsageError
from ..scenegen import PROFILES, draw_seed, generate
from .conform import run_conform

# The two folders a sweep writes inside its --out folder.
SCENES, STORE = "scenes", "store"


def run_sweep(
    count: int,
    out: str | Path,
    seed: int | None = None,
    profile: str = "small",
    jobs: int = 1,
    report: str | Path | None = None,
    json_path: str | Path | None = None,
    junit: str | Path | None = None,
    refs: str | Path | None = None,
) -> SuiteResult:
    """Generate `count` scenes of (`seed`, `profile`) into OUT/scenes and judge each
    through `tracer conform --store OUT/store`: a sweep that stopped resumes there,
    and `tracer report OUT/store` rebuilds its report."""
    if count < 1:
        raise UsageError(f"--generate: expected a positive count, got {count}")
    if profile not in PROFILES:
        raise UsageError(f"--profile: expected one of {', '.join(PROFILES)}, got {profile!r}")
    seed = draw_seed() if seed is None else seed
    out = Path(out)
    print(f"seed {seed} (profile {profile}, {count} scenes): {quote(out / SCENES)}", flush=True)
    generate(seed, count, profile, out / SCENES)
    return run_conform(
        [out / SCENES],
        jobs=jobs,
        report=report,
        json_path=json_path,
        junit=junit,
        refs=refs,
        store=out / STORE,
    )
