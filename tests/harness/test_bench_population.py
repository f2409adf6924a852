"""`tracer bench --generate N [--seed S]`: the population's plumbing at tiny sizes,
made-up timings in place of renders (no renderer runs)."""

from __future__ import annotations

import types

import numpy as np
import pytest

from harness import bench_population
from harness.bench_timing import Timed

from .report_fixture import BENCH_SCENE, _scene_bench


def fake_interleaved(renders):
    """Times by role: the tracer 1 s; the anchor as many seconds as the scene's renders
    are wide / 40 (rounds 10% apart), the AOV integrator twice that."""
    scene = renders["scene"]()
    ratio = scene.camera.width / 40
    image = types.SimpleNamespace(image=np.ones((2, 2, 3), dtype=np.float32))
    times = {"tracer": [1.0, 1.0, 1.0], "anchor": [ratio, 1.1 * ratio, 0.9 * ratio]}
    times["aov"] = [2 * t for t in times["anchor"]]
    warmup = types.SimpleNamespace(compile_seconds=0.25)
    return {role: Timed(warmup, image, t) for role, t in times.items()}


@pytest.fixture
def fake_renders(monkeypatch):
    def renders(scene, spp):
        return {"scene": lambda: scene}

    monkeypatch.setattr(bench_population, "population_renders", renders)
    monkeypatch.setattr(bench_population, "interleaved", fake_interleaved)


def test_population_prints_its_seed_and_gives_figures_median_and_worst(fake_renders):
    lines: list[str] = []
    pop = bench_population.run_population(3, 7, (4, 16), profile="small", log=lines.append)
    assert lines[0].startswith("population: seed 7 (profile small, 3 scenes")
    assert "--count 3 --seed 7" in lines[0]
    assert len(pop["scenes"]) == 3 and pop["seed"] == 7 and pop["seed_text"] == "7"
    ratios = sorted(s["size"][0] / 40 for s in pop["scenes"])
    assert len(set(ratios)) == 3  # scenes of three widths: median and worst differ
    for spp in ("4", "16"):
        s = pop["summary"][spp]
        assert s["median_ratio"] == pytest.approx(ratios[1])
        assert s["worst_ratio"] == pytest.approx(ratios[0])
        assert s["worst_aov_ratio"] == pytest.approx(2 * ratios[0])
        assert s["worst_spread"] == pytest.approx([0.9 * ratios[0], 1.1 * ratios[0]])
        worst = min(pop["scenes"], key=lambda x: x["size"][0])
        assert s["worst_scene"] == worst["file"]
    figures = pop["scenes"][0]["figures"]
    assert [f["spp"] for f in figures] == [4, 16]
    assert [f["sampler"] for f in figures] == ["stratified", "stratified"]
    assert figures[0]["anchor_compile_seconds"] == 0.25
    assert figures[0]["anchor_aov_difference"] == 0.0


def test_the_same_seed_draws_the_same_scenes_and_none_draws_one(fake_renders, monkeypatch):
    def sizes(seed):
        pop = bench_population.run_population(2, seed, (4,), "small", log=lambda _: None)
        return pop["seed"], [s["size"] for s in pop["scenes"]]

    assert sizes(11) == sizes(11)
    monkeypatch.setattr(bench_population, "draw_seed", lambda: 11)
    assert sizes(None) == sizes(11)


def test_sampler_is_stratified_only_on_square_spp():
    assert [bench_population.sampler_for(n) for n in (1, 4, 8, 16)] == [
        "stratified",
        "stratified",
        "independent",
        "stratified",
    ]


def test_bench_writes_the_population_its_reader_accepts(tmp_path, monkeypatch, fake_renders):
    import sys

    from harness.bench_schema import read_bench
    from harness.commands import bench as command
    from harness.results import SCHEMA_VERSION

    monkeypatch.setattr(command, "bench_scene", _scene_bench)
    reference = types.ModuleType("reference")
    reference.variant_and_version = lambda: ("llvm_ad_rgb", "3.9.1")
    monkeypatch.setitem(sys.modules, "reference", reference)
    out = tmp_path / "bench.json"
    command.run_bench(
        [BENCH_SCENE], [16], out, generate=2, seed=3, population_spps=(16,), profile="small"
    )
    record = read_bench(out)
    assert record["schema_version"] == SCHEMA_VERSION == 2
    population = record["bench"]["population"]
    assert population["seed"] == 3 and len(population["scenes"]) == 2
    assert "anchor" in record["bench"]["renderers"]["mitsuba-stratified"]


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--generate", "0"], "--generate: expected at least 1"),
        (["--seed", "4"], "--seed: only with --generate"),
        (["--generate", "2", "--seed", "-1"], "--seed: expected an integer >= 0"),
    ],
)
def test_bad_population_options_are_one_line_and_exit_2(args, words, capsys, tmp_path):
    from harness.cli import main

    assert main(["bench", str(BENCH_SCENE), "--json", str(tmp_path / "b.json"), *args]) == 2
    err = capsys.readouterr().err
    assert words in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "b.json").exists()
