"""The bench's generated population: `tracer bench --generate N [--seed S]`.

Scenes 0..N-1 of a seed (drawn and printed when none is given) of the scene
generator's `bench` profile (`harness.scenegen`), written to a temporary folder
and timed at equal spp: the tracer, the anchor (`reference.anchor_render`:
Mitsuba's plain Whitted integrator in llvm) and, apart, the AOV integrator
(`reference.aov_render`), in turns (`harness.bench_timing.interleaved`). Per
scene: seconds, samples per second and the ratios tracer/anchor and
tracer/AOV; over the population, per spp, their median and worst (the lowest
ratio, with its scene and the spread of its per-round ratios). No converged
reference is rendered: these are throughput figures, not errors.
"""

from __future__ import annotations

import math
import statistics
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

import tracer

from .bench_timing import interleaved, median_seconds
from .scenegen.population import draw_seed, generate

POPULATION_PROFILE = "bench"
# The population's spp when `--spp` is not given: one point, as the whole-process runs.
POPULATION_SPP = 16


def sampler_for(spp: int) -> str:
    """Stratified where `spp` is a square (Mitsuba rounds other counts up), else independent."""
    return "stratified" if math.isqrt(spp) ** 2 == spp else "independent"


def population_renders(scene: tracer.Scene, spp: int) -> dict[str, Callable[[], object]]:
    """The three configurations timed on a generated scene, by role."""
    from reference import anchor_render, aov_render

    sampler = sampler_for(spp)
    return {
        "tracer": lambda: tracer.render(scene, spp=spp),
        "anchor": anchor_render(scene, spp, sampler),
        "aov": aov_render(scene, spp, sampler),
    }


def _relative_difference(a: np.ndarray, b: np.ndarray) -> float:
    """Largest pixel difference of two images, relative to the brighter's peak (at least 1)."""
    scale = max(1.0, float(np.max(np.abs(b))))
    return float(np.max(np.abs(a.astype(np.float64) - b))) / scale


def spp_figures(scene: tracer.Scene, spp: int) -> dict:
    """One generated scene at one spp: times, rates, ratios, and anchor against AOV."""
    timed = interleaved(population_renders(scene, spp))
    seconds = {role: median_seconds(t) for role, t in timed.items()}
    samples = scene.camera.width * scene.camera.height * spp
    rounds = [a / t for a, t in zip(timed["anchor"].times, timed["tracer"].times, strict=True)]
    return {
        "spp": spp,
        "sampler": sampler_for(spp),
        "seconds": seconds,
        "msamples_per_second": {role: samples / s / 1e6 for role, s in seconds.items()},
        "ratio": seconds["anchor"] / seconds["tracer"],
        "aov_ratio": seconds["aov"] / seconds["tracer"],
        "ratio_spread": [min(rounds), max(rounds)],
        "anchor_compile_seconds": getattr(timed["anchor"].warmup, "compile_seconds", None),
        "anchor_aov_difference": _relative_difference(
            timed["anchor"].result.image, timed["aov"].result.image
        ),
    }


def summary(scenes: list[dict], spps: Sequence[int]) -> dict[str, dict]:
    """Per spp: the median and worst tracer/anchor and tracer/AOV ratios."""
    out = {}
    for index, spp in enumerate(spps):
        rows = [(s["figures"][index], s["file"]) for s in scenes]
        worst, worst_file = min(rows, key=lambda row: row[0]["ratio"])
        out[str(spp)] = {
            "scenes": len(rows),
            "median_ratio": statistics.median(f["ratio"] for f, _ in rows),
            "worst_ratio": worst["ratio"],
            "worst_scene": worst_file,
            "worst_spread": worst["ratio_spread"],
            "median_aov_ratio": statistics.median(f["aov_ratio"] for f, _ in rows),
            "worst_aov_ratio": min(f["aov_ratio"] for f, _ in rows),
        }
    return out


def run_population(
    count: int,
    seed: int | None,
    spps: Sequence[int] = (POPULATION_SPP,),
    profile: str = POPULATION_PROFILE,
    log: Callable[[str], None] = print,
) -> dict:
    """Generate and time the population; the record `tracer bench --json` keeps."""
    seed = draw_seed() if seed is None else seed
    log(f"population: seed {seed} (profile {profile}, {count} scenes; the same scenes:"
        f" python -m harness.scenegen --profile {profile} --count {count} --seed {seed}"
        " --out DIR)")  # fmt: skip
    records: list[dict] = []
    scenes = []
    with tempfile.TemporaryDirectory(prefix="tracer-bench-population-") as folder:
        paths = generate(seed, count, profile, Path(folder) / "scenes", None,
                         lambda s: records.append(dict(s.record)))  # fmt: skip
        for path, record in zip(paths, records, strict=True):
            scene = tracer.load_scene(path)
            figures = [spp_figures(scene, spp) for spp in spps]
            scenes.append({**record, "figures": figures})
            log(_scene_line(scenes[-1]))
    return {
        "seed": seed,
        "seed_text": str(seed),
        "profile": profile,
        "count": count,
        "spps": list(spps),
        "scenes": scenes,
        "summary": summary(scenes, spps),
    }


def _scene_line(scene: dict) -> str:
    w, h = scene["size"]
    parts = [
        f"{f['spp']} spp: tracer {f['msamples_per_second']['tracer']:.2f},"
        f" anchor {f['msamples_per_second']['anchor']:.2f},"
        f" AOV {f['msamples_per_second']['aov']:.2f} Msamp/s,"
        f" tracer/anchor x{f['ratio']:.2f}, tracer/AOV x{f['aov_ratio']:.2f}"
        for f in scene["figures"]
    ]
    return f"  {scene['file']} {w}x{h}: " + "; ".join(parts)


def summary_lines(population: dict) -> list[str]:
    """The median and worst of the population, one line per spp."""
    lines = [f"population of seed {population['seed']} ({population['count']} scenes):"]
    for spp, s in population["summary"].items():
        lo, hi = s["worst_spread"]
        lines.append(
            f"  {spp} spp: tracer/anchor median x{s['median_ratio']:.2f}, worst"
            f" x{s['worst_ratio']:.2f} ({s['worst_scene']}, rounds x{lo:.2f}..x{hi:.2f});"
            f" tracer/AOV median x{s['median_aov_ratio']:.2f}, worst x{s['worst_aov_ratio']:.2f}"
        )
    return lines
