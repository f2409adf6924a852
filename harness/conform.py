"""The conformance run: render each scene with both renderers, compare, judge.

A scene passes when its whole image and every feature it declares meet its
gates. Each feature with a mask of its own (a primitive kind, shadows,
reflections) is judged inside the union of both renderers' masks, so a failure
names the feature that broke; a declared feature whose mask is empty in either
renderer fails. A feature passes the suite only when every scene that
declares it passes it.

FLIP (LDR, `harness.flip`) is measured once per scene on the judged pair and
reported for the image and inside each feature's mask; it gates only a scene
whose `[gate]` sets `flip_max`, and then the whole image's mean alone.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import tracer

from .errors import BadInputs, UsageError
from .feature_masks import feature_mask, has_own_mask
from .gates import Limits, limits_for
from .metrics import CLIP_WARNING_FRACTION, ComparisonMaps, Metrics, compare_images
from .noise_gate import (
    Bias,
    Excess,
    halves_replica,
    measure_bias,
    measure_excess,
    predicted_maps,
    tracer_replica,
)
from .scene_files import load_scene_files

log = logging.getLogger("tracer.conform")
# Mitsuba's samples per pixel in the suite. Anti-aliased edges are the only
# noisy pixels of a Whitted image; at 1024 spp the reference's edge noise is
# half that of the tracer at the suite scenes' 256, so the comparison measures
# the tracer. (At 64 against 256 spp, Mitsuba fails the per-feature gates
# against itself on small masks: noise, not divergence.)
REFERENCE_SPP = 1024
# The suite's seed for the tracer; the reference uses its own fixed seed.
SUITE_SEED = 0
# Wall-clock budget of one scene (both renders and the comparison), past which
# it is recorded as an error and the suite goes on. The slowest suite scene,
# 320x240 with an uncached 1024-spp reference, takes about 40 s on 2 cores (16
# passes of 2.5 s); ten minutes leaves 15 times that for -j contention and slow
# CI machines, yet ends a scene that hangs (or one at the limits, hours long).
SCENE_TIMEOUT_SECONDS = 600.0
# The seed of the tracer's second render, which only estimates its noise.
NOISE_SEED = SUITE_SEED + 1
# Seeds of the reference's two independent halves (the passes of seed s use
# s + i * a large odd stride, so the halves never share a pass's seed).
REFERENCE_HALF_SEEDS = (0, 1)
# The reference's sampler (that of `reference.cached_reference` by default).
REFERENCE_SAMPLER = "stratified"


@dataclass(frozen=True)
class FeatureVerdict:
    feature: str
    passed: bool
    metrics: Metrics
    pixels_tracer: int  # pixels of the feature's mask in the tracer's image
    pixels_reference: int
    failures: tuple[str, ...]
    # What the two renderers' noise alone gives inside the mask, and the bias
    # test (`harness.noise_gate`); None where no noise was estimated.
    predicted: Metrics | None = None
    bias: Bias | None = None
    excess: Excess | None = None


@dataclass(eq=False)
class SceneResult:
    """One scene's verdict, figures and (for the report) images and maps."""

    path: str
    title: str
    description: str
    features: tuple[str, ...]
    passed: bool
    limits: Limits
    exposure: float
    overall: Metrics
    verdicts: dict[str, FeatureVerdict]
    failures: tuple[str, ...]
    warnings: tuple[str, ...]
    tracer_seconds: float
    reference_seconds: float
    reference_cached: bool
    reference_variant: str
    mitsuba_version: str
    spp: int
    reference_spp: int
    faults: tuple[str, ...] = ()
    images: dict[str, np.ndarray] = field(default_factory=dict, repr=False)
    # Why the scene could not be judged (an internal error or its time budget); None if judged.
    error: str | None = None
    overall_predicted: Metrics | None = None  # as in FeatureVerdict, for the whole image
    overall_bias: Bias | None = None
    overall_excess: Excess | None = None
    reference_store: str | None = None  # the store the reference was read from (--refs)

    @property
    def failed_features(self) -> list[str]:
        return [f for f, v in self.verdicts.items() if not v.passed]


@dataclass(frozen=True, eq=False)
class Estimate:
    """One renderer's image with its noise replica and its masks (`harness.noise_gate`)."""

    image: np.ndarray
    noise: np.ndarray
    pair: tuple[np.ndarray, np.ndarray]  # the two renders its noise is measured from
    kinds: np.ndarray
    shadowed: np.ndarray
    reflected: np.ndarray


@dataclass(frozen=True, eq=False)
class Judge:
    """Everything a verdict reads: both estimates, their maps and predicted maps, the limits."""

    tracer: Estimate
    reference: Estimate
    maps: ComparisonMaps
    predicted: ComparisonMaps  # what the noise alone gives (noise_gate.predicted_maps)
    limits: Limits

    def judge(self, mask: np.ndarray | None) -> tuple[Metrics, Metrics, Bias, Excess, list[str]]:
        """Figures, predicted figures, bias, Delta E excess and failures inside `mask`
        (None: all pixels), by `harness.noise_gate`'s two tests."""
        metrics, predicted = self.maps.metrics(mask), self.predicted.metrics(mask)
        if metrics.pixels == 0:
            nan = float("nan")
            return metrics, predicted, Bias(nan, nan, False), Excess(nan, nan, False), []
        noise = self.tracer.noise + self.reference.noise
        # The background's radiance is a constant of the scene in both images; in
        # a relative bias it would only dilute what the surfaces show.
        seen = (self.tracer.kinds != 0) | (self.reference.kinds != 0)
        bias = measure_bias(
            self.tracer.image,
            self.reference.image,
            noise,
            seen if mask is None else mask & seen,
            self.limits.bias_max,
        )
        margin = self.limits.delta_e_mean_max
        excess = measure_excess(self.maps.delta_e, self.predicted.delta_e, margin, mask)
        failures = [bias.describe(self.limits.bias_max)] if bias.failed else []
        if excess.failed:
            failures.append(excess.describe(metrics.delta_e_mean, predicted.delta_e_mean, margin))
        if mask is None:
            failures += self.flip_failures(metrics)
        return metrics, predicted, bias, excess, failures

    def flip_failures(self, metrics: Metrics) -> list[str]:
        """The whole image's FLIP gate, where the scene sets one: a fixed limit with no
        noise model, so it judges the image, never a small mask."""
        limit = self.limits.flip_max
        if limit is None or metrics.flip <= limit:
            return []
        return [f"FLIP mean {metrics.flip:.4f} exceeds the gate of {limit:g}"]


def judge_feature(feature: str, j: Judge) -> FeatureVerdict:
    """One feature's verdict, inside the union of both sides' masks for it."""
    mine, theirs = feature_mask(feature, j.tracer), feature_mask(feature, j.reference)
    metrics, predicted, bias, excess, failures = j.judge(mine | theirs)
    failures = [f"{feature}: {f}" for f in failures]
    if has_own_mask(feature):
        for who, mask in (("tracer", mine), ("reference", theirs)):
            if not mask.any():
                failures.insert(0, f"{feature}: empty mask in the {who}")
    return FeatureVerdict(
        feature,
        not failures,
        metrics,
        int(mine.sum()),
        int(theirs.sum()),
        tuple(failures),
        predicted,
        bias,
        excess,
    )


def judge_pair(scene: tracer.Scene, a: Estimate, b: Estimate, flip: bool = True) -> Judge:
    """The judge of estimate `a` against `b` under `scene`'s gates."""
    exposure = scene.gate.exposure
    maps = compare_images(a.image, b.image, exposure, flip=flip)
    predicted = predicted_maps(a.pair, b.pair, exposure)
    return Judge(a, b, maps, predicted, limits_for(scene.gate))


def tracer_estimate(
    scene: tracer.Scene, spp=None, faults=(), adaptive=False, left=lambda: None
) -> tuple[Estimate, object]:
    """The judged render (seed SUITE_SEED) and its noise replica from a second seed;
    `left()` is the time budget left for each render (None: no limit)."""

    def render(seed: int) -> tracer.RenderResult:
        return tracer.render(
            scene, spp=spp, seed=seed, faults=faults, adaptive=adaptive, timeout=left()
        )

    first, second = render(SUITE_SEED), render(NOISE_SEED)
    noise = tracer_replica(first.image, second.image)
    pair = (first.image, second.image)
    return Estimate(first.image, noise, pair, first.kinds, first.shadowed, first.reflected), first


def reference_halves(
    scene: tracer.Scene, spp: int | None = None, reference_spp: int = REFERENCE_SPP
):
    """The (spp, seed) of each half of the reference `conform_scene` judges `scene` against."""
    half = max(1, max(reference_spp, spp or scene.render.spp) // 2)
    return [(half, seed) for seed in REFERENCE_HALF_SEEDS]


def _reference_halves(scene: tracer.Scene, halves, variant, refresh, refs) -> list:
    """The halves from the store `refs` (checked: `harness.reference_store`), else the cache."""
    if refs is not None:
        from .reference_store import ReferenceStore

        store = ReferenceStore(refs)
        problem = store.check(scene, halves, REFERENCE_SAMPLER)
        if problem is not None:
            raise BadInputs([UsageError(problem)])
        log.debug(f"{scene.path}: reference from {store.label}, entry {store.find(scene.path)}")
        return store.read(scene)
    from reference import cached_reference

    log.debug(f"{scene.path}: reference halves {halves} from the cache (rendered when missing)")
    return [
        cached_reference(
            scene, spp=spp, seed=seed, sampler=REFERENCE_SAMPLER, variant=variant, refresh=refresh
        )
        for spp, seed in halves
    ]


def reference_estimate(
    scene: tracer.Scene, halves, variant=None, refresh=False, refs=None
) -> tuple[Estimate, dict]:
    """The mean of two independent halves, their replica and masks' union."""
    a, b = _reference_halves(scene, halves, variant, refresh, refs)
    image = ((a.image.astype(np.float64) + b.image) / 2.0).astype(np.float32)
    estimate = Estimate(
        image,
        halves_replica(a.image, b.image),
        (a.image, b.image),
        a.kinds | b.kinds,
        a.shadowed | b.shadowed,
        a.reflected | b.reflected,
    )
    about = {
        "seconds": a.seconds + b.seconds,
        "cached": bool(getattr(a, "from_cache", False) and getattr(b, "from_cache", False)),
        "variant": a.variant,
        "mitsuba_version": a.mitsuba_version,
        "spp": a.spp + b.spp,
    }
    return estimate, about


def _warnings(scene: tracer.Scene, maps: ComparisonMaps) -> list[str]:
    out = []
    for who, fraction in zip(("tracer", "reference"), maps.clipped_fraction, strict=True):
        if fraction > CLIP_WARNING_FRACTION:
            out.append(
                f"{fraction:.1%} of the {who}'s pixels clip at exposure {scene.gate.exposure:g}: "
                "brightness errors there are hidden"
            )
    return out


def conform_scene(
    scene: tracer.Scene,
    spp: int | None = None,
    reference_spp: int = REFERENCE_SPP,
    faults: Iterable[str] = (),
    refresh: bool = False,
    variant: str | None = None,
    keep_images: bool = False,
    adaptive: bool = False,
    timeout: float | None = None,
    refs: str | Path | None = None,
) -> SceneResult:
    """Render `scene` with both renderers and judge it against its gates; `adaptive`
    renders the tracer's image in its adaptive mode, judged by the same gates.

    Both renderers' renders together stop at `timeout` seconds with
    `tracer.render.RenderTimeout`. With `refs`, the reference is read from that
    store (`harness.reference_store`) and Mitsuba is never imported; a missing
    or stale entry raises `BadInputs` naming what changed.
    """
    faults = tuple(faults)
    deadline = None if timeout is None else time.monotonic() + timeout

    def left() -> float | None:
        return None if deadline is None else max(deadline - time.monotonic(), 1e-3)

    mine, result = tracer_estimate(scene, spp, faults, adaptive, left)
    halves = reference_halves(scene, spp, reference_spp)
    if refs is not None:
        theirs, about = reference_estimate(scene, halves, variant, refresh, refs)
    else:
        from reference.render import time_budget

        with time_budget(left()):
            theirs, about = reference_estimate(scene, halves, variant, refresh)
    exposure = scene.gate.exposure
    j = judge_pair(scene, mine, theirs)
    maps = j.maps
    overall, overall_predicted, overall_bias, overall_excess, image_failures = j.judge(None)
    failures = [f"image: {f}" for f in image_failures]
    verdicts = {f: judge_feature(f, j) for f in scene.info.features}
    for v in verdicts.values():
        failures += v.failures
    images = {}
    if keep_images:
        images = {
            "tracer": result.image,
            "reference": theirs.image,
            "delta_e": maps.delta_e.astype(np.float32),
            "ssim": maps.ssim.astype(np.float32),
            "flip": maps.flip.astype(np.float32),
        }
    return SceneResult(
        path=str(scene.path),
        title=scene.info.title,
        description=scene.info.description,
        features=scene.info.features,
        passed=not failures,
        limits=j.limits,
        exposure=exposure,
        overall=overall,
        verdicts=verdicts,
        failures=tuple(failures),
        overall_predicted=overall_predicted,
        overall_bias=overall_bias,
        overall_excess=overall_excess,
        warnings=tuple(_warnings(scene, maps)),
        tracer_seconds=result.seconds,
        reference_seconds=about["seconds"],
        reference_cached=about["cached"],
        reference_variant=about["variant"],
        mitsuba_version=about["mitsuba_version"],
        spp=result.spp,
        reference_spp=about["spp"],
        faults=faults,
        images=images,
        reference_store=None if refs is None else str(refs),
    )


def error_result(
    scene: tracer.Scene, reason: str, faults: Iterable[str] = (), keep_images: bool = False
) -> SceneResult:
    """The result of a scene that could not be judged: failed, with `reason` as its error.

    With `keep_images`, black images and empty maps of the scene's size stand in for
    the renders, so a report shows the scene and its reason like any other.
    """
    nan = float("nan")
    images = {}
    if keep_images:
        h, w = scene.camera.height, scene.camera.width
        black = np.zeros((h, w, 3), dtype=np.float32)
        images = {"tracer": black, "reference": black}
        images |= {m: np.zeros((h, w), dtype=np.float32) for m in ("delta_e", "ssim", "flip")}
    return SceneResult(
        path=str(scene.path),
        title=scene.info.title,
        description=scene.info.description,
        features=scene.info.features,
        passed=False,
        limits=limits_for(scene.gate),
        exposure=scene.gate.exposure,
        overall=Metrics(0, nan, nan, nan, nan),
        verdicts={},
        failures=(f"error: {reason}",),
        warnings=(),
        tracer_seconds=nan,
        reference_seconds=nan,
        reference_cached=False,
        reference_variant="",
        mitsuba_version="",
        spp=scene.render.spp,
        reference_spp=0,
        faults=tuple(faults),
        images=images,
        error=reason,
    )


@dataclass(eq=False)
class SuiteResult:
    scenes: list[SceneResult]
    seconds: float
    faults: tuple[str, ...] = ()

    @property
    def passed(self) -> bool:
        return all(s.passed for s in self.scenes)

    @property
    def errors(self) -> list[SceneResult]:
        """The scenes that could not be judged (an internal error or a timeout)."""
        return [s for s in self.scenes if s.error is not None]

    def feature_verdicts(self) -> dict[str, dict]:
        """Per feature: passed (every scene that declares it passes it) and its scenes."""
        out: dict[str, dict] = {}
        for s in self.scenes:
            for f, v in s.verdicts.items():
                entry = out.setdefault(f, {"passed": True, "scenes": []})
                entry["scenes"].append(s.path)
                entry["passed"] = entry["passed"] and v.passed
        return dict(sorted(out.items()))


def select_scenes(
    paths: Sequence[str | Path],
    feature: str | None = None,
    allow_outside: bool = False,
    parameters: dict[str, str] | None = None,
) -> list[tracer.Scene]:
    """Load the scenes (a folder stands for its *.toml and *.xml) and keep those declaring
    `feature`; `parameters` are the ``-D`` values of the XML scenes (over several files,
    each takes those it uses: `harness.scene_files.SharedParameters`).

    Every file is loaded before any error is raised: `BadInputs` lists each refused one.
    """
    loaded = [s for _, s in load_scene_files(paths, allow_outside, parameters)]
    refused = [s for s in loaded if isinstance(s, tracer.SceneError)]
    scenes = [s for s in loaded if not isinstance(s, tracer.SceneError)]
    if refused:
        raise BadInputs(refused)
    if feature is not None:
        if feature not in tracer.FEATURES:
            raise ValueError(f"--feature: unknown feature '{feature}'")
        scenes = [s for s in scenes if feature in s.info.features]
    return scenes


def conform(
    scenes: Sequence[tracer.Scene],
    faults: Iterable[str] = (),
    refresh: bool = False,
    variant: str | None = None,
    keep_images: bool = False,
    on_scene: Callable[[SceneResult], None] | None = None,
) -> SuiteResult:
    """Run `conform_scene` over `scenes` in order; `on_scene` sees each result as it comes."""
    faults = tuple(faults)
    start = time.perf_counter()
    results = []
    for scene in scenes:
        r = conform_scene(
            scene, faults=faults, refresh=refresh, variant=variant, keep_images=keep_images
        )
        results.append(r)
        if on_scene:
            on_scene(r)
    return SuiteResult(results, time.perf_counter() - start, faults)
