"""A small synthetic conformance run for report tests: no renderer needed."""

from __future__ import annotations

import numpy as np

from harness.conform import FeatureVerdict, SceneResult, SuiteResult
from harness.gates import Limits
from harness.metrics import compare_images
from harness.results import conform_record

HOSTILE_TITLE = '<script>window.__pwned = 1</script><img src=x onerror="window.__pwned = 2">'


def scene_result(
    name: str,
    title: str,
    broken: bool,
    path: str | None = None,
    description: str = "a <b>description</b> & more",
) -> SceneResult:
    rng = np.random.default_rng(len(name))
    a = rng.uniform(0.1, 0.8, (30, 40, 3)).astype(np.float32)
    b = a.copy()
    if broken:
        b[5:15, 10:20] *= 1.5
    maps = compare_images(a, b)
    limits = Limits()
    overall = maps.metrics()
    failures = tuple(f"image: {f}" for f in limits.failures(overall))
    verdict = FeatureVerdict("sphere", not failures, overall, 1200, 1200, failures)
    return SceneResult(
        path=path or f"scenes/{name}.toml",
        title=title,
        description=description,
        features=("sphere",),
        passed=not failures,
        limits=limits,
        exposure=1.0,
        overall=overall,
        verdicts={"sphere": verdict},
        failures=failures,
        warnings=(),
        tracer_seconds=0.01,
        reference_seconds=0.5,
        reference_cached=False,
        reference_variant="llvm_ad_rgb",
        mitsuba_version="3.9.1",
        spp=16,
        reference_spp=64,
        images={
            "tracer": a,
            "reference": b,
            "delta_e": maps.delta_e.astype(np.float32),
            "ssim": maps.ssim.astype(np.float32),
        },
    )


def synthetic_suite() -> tuple[SuiteResult, dict]:
    suite = SuiteResult(
        [
            scene_result("good-scene", "A passing scene", False),
            scene_result("bad-scene", HOSTILE_TITLE, True),
        ],
        seconds=1.5,
    )
    return suite, conform_record(suite)


def suite_of(results: list[SceneResult]) -> tuple[SuiteResult, dict]:
    """A run of these scene results and its results record."""
    suite = SuiteResult(results, seconds=1.5)
    return suite, conform_record(suite)
