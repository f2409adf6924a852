"""The benchmark's arithmetic, on made-up runs: no renderer needed."""

from __future__ import annotations

import pytest

from harness.bench_analysis import derived, time_to_error
from harness.bench_records import Run, SceneBench
from harness.bench_renderers import AOV_RENDERER
from harness.bench_report import bench_plots
from harness.bench_timing import interleaved
from harness.cpu_steal import CpuTicks, steal_fraction
from harness.report import build_report, render_html

from .report_fixture import synthetic_suite


def run(renderer: str, spp: int, seconds: float, error: float, rays: int = 0) -> Run:
    return Run(renderer, spp, spp, seconds, (seconds,), None, error, error * 10, 0.99, rays, 100)


def power_law(renderer: str, seconds_per_spp: float, error_at_1: float) -> list[Run]:
    # Error falling as spp^-0.75 while time grows linearly: a straight line in log-log.
    return [
        run(renderer, spp, seconds_per_spp * spp, error_at_1 * spp**-0.75, 1000 * spp)
        for spp in (1, 4, 16, 64, 256)
    ]


def test_time_to_error_interpolates_on_the_log_log_curve():
    runs = power_law("tracer", 0.01, 0.5)
    target = 0.5 * 10**-0.75  # reached at exactly 10 spp
    assert time_to_error(runs, target) == pytest.approx(0.1, rel=1e-9)
    assert time_to_error(runs, 1e-9) is None  # never reached
    assert time_to_error(runs, 1.0) == pytest.approx(0.01)  # the cheapest run already does


def test_derived_ratios_name_the_fastest_configurations():
    bench = SceneBench("s.toml", "s", 10, 10, False)
    bench.runs = (
        power_law("tracer", 0.01, 0.1)
        + power_law("tracer-adaptive", 0.002, 0.1)
        + power_law("mitsuba-stratified", 0.03, 0.1)
        + power_law("mitsuba-multijitter", 0.02, 0.1)
    )
    bench.thread_seconds = {"1": 1.8, "all": 1.0}
    bench.dispatch_seconds = {"kind": 1.0, "virtual": 1.25}
    d = derived(bench)
    assert d["throughput"][16]["ratio"] == pytest.approx(3.0)
    e = d["equal_error"]["0.005"]
    assert (e["fastest_tracer"], e["fastest_mitsuba"]) == ("tracer-adaptive", "mitsuba-multijitter")
    assert e["speedup"] == pytest.approx(10.0)
    assert d["thread_scaling"] == pytest.approx(1.8)
    assert d["virtual_over_kind"] == pytest.approx(1.25)


def test_the_aov_integrator_is_shown_apart_and_never_taken_for_the_anchor():
    bench = SceneBench("s.toml", "s", 10, 10, False)
    # The AOV integrator made-up faster than the anchor: were it taken for Mitsuba's
    # best, it would be the fastest Mitsuba at equal error and the ratio's denominator.
    bench.runs = (
        power_law("tracer", 0.01, 0.1)
        + power_law("mitsuba-stratified", 0.03, 0.1)
        + power_law(AOV_RENDERER, 0.002, 0.1)
    )
    d = derived(bench)
    t = d["throughput"][16]
    assert t["ratio"] == pytest.approx(3.0) and t["aov_ratio"] == pytest.approx(0.2)
    assert t["mitsuba_msps"] == pytest.approx(16 * 100 / 0.48 / 1e6)
    e = d["equal_error"]["0.005"]
    assert e["fastest_mitsuba"] == "mitsuba-stratified" and e["speedup"] == pytest.approx(3.0)
    assert e["times"][AOV_RENDERER] is not None  # timed and kept, apart
    bench.runs = [r for r in bench.runs if r.renderer != AOV_RENDERER]
    assert derived(bench)["throughput"][16]["aov_ratio"] is None  # none run: none claimed


def test_interleaved_warms_up_then_alternates_and_keeps_the_results():
    calls: list[str] = []

    def render(name: str):
        calls.append(name)
        return len(calls)

    runs = interleaved({"a": lambda: render("a"), "b": lambda: render("b")}, 3)
    assert calls == ["a", "b"] * 4
    assert set(runs) == {"a", "b"}
    assert all(len(t.times) == 3 and all(v >= 0 for v in t.times) for t in runs.values())
    assert (runs["a"].warmup, runs["a"].result, runs["b"].result) == (1, 7, 8)


def test_cheap_renders_run_more_often_per_round_and_slow_ones_once():
    from harness.bench_timing import CHEAP_ROUND_SECONDS, CHEAP_RUNS_PER_ROUND, runs_per_round

    assert runs_per_round(2.0, CHEAP_ROUND_SECONDS) == 1
    assert runs_per_round(CHEAP_ROUND_SECONDS / 2.5, CHEAP_ROUND_SECONDS) == 3
    assert runs_per_round(CHEAP_ROUND_SECONDS / 1.5, CHEAP_ROUND_SECONDS) == 2
    assert runs_per_round(1e-9, CHEAP_ROUND_SECONDS) == CHEAP_RUNS_PER_ROUND
    assert runs_per_round(1e-9, 0.0) == 1


def test_short_rounds_go_on_until_they_span_the_time_asked_up_to_the_cap(monkeypatch):
    from harness import bench_timing

    def count(**kw):
        return len(interleaved({"a": lambda: None}, 3, **kw)["a"].times)

    assert count(span_seconds=60.0, max_repeats=7) == 7  # instant rounds: to the cap
    assert count(span_seconds=0.0, max_repeats=7) == 3
    assert count() == 3
    # Rounds of 2 s each (every reading of the clock moves it 1 s): three of them
    # already span 5 s, so no more follow.
    clock = iter(range(1000))
    monkeypatch.setattr(bench_timing.time, "perf_counter", lambda: float(next(clock)))
    assert count(span_seconds=5.0, max_repeats=7) == 3


def test_curves_take_turns_at_each_spp_and_come_back_grouped(monkeypatch):
    import types

    import numpy as np

    from harness import bench, bench_timing

    calls: list[tuple[str, int]] = []

    def renders_at(scene, spp):
        def render(name):
            calls.append((name, spp))
            if name == "tracer":  # a RenderResult says what it traced; a ReferenceRender does not
                return types.SimpleNamespace(image=np.zeros(1), mean_spp=spp / 2, rays=spp)
            return types.SimpleNamespace(image=np.zeros(1), spp=spp)

        return {n: (lambda n=n: render(n)) for n in ("tracer", "mitsuba-stratified")}

    monkeypatch.setattr(bench, "_renders_at", renders_at)
    monkeypatch.setattr(bench, "_errors", lambda image, reference: (0.1, 0.2, 0.9))
    scene = types.SimpleNamespace(camera=types.SimpleNamespace(width=2, height=3))
    runs = bench.curve_runs(scene, np.zeros(1), [1, 4])
    # Per spp: one warm-up each, then rounds with the two renderers alternating;
    # these instant renders are the cheapest kind, run CHEAP_RUNS_PER_ROUND times a
    # round, and their rounds never fill CURVE_SPAN_SECONDS, so there are MAX_ROUNDS.
    cheap = bench_timing.CHEAP_RUNS_PER_ROUND
    rounds = (
        [("tracer", 1)] * cheap + [("mitsuba-stratified", 1)] * cheap
    ) * bench_timing.MAX_ROUNDS
    per_spp = [("tracer", 1), ("mitsuba-stratified", 1)] + rounds
    assert calls == per_spp + [(n, 4) for n, _ in per_spp]
    assert [(r.renderer, r.spp) for r in runs] == [
        ("tracer", 1),
        ("tracer", 4),
        ("mitsuba-stratified", 1),
        ("mitsuba-stratified", 4),
    ]
    assert [r.mean_spp for r in runs] == [0.5, 2.0, 1, 4]  # Mitsuba takes exactly its spp
    assert runs[1].rays == 4 and runs[2].rays is None and runs[0].pixels == 6


def test_steal_fraction_is_the_stolen_share_of_the_ticks_between_readings():
    assert steal_fraction(CpuTicks(1000, 100), CpuTicks(1400, 200)) == pytest.approx(0.25)
    assert steal_fraction(None, CpuTicks(1, 0)) is None
    assert steal_fraction(CpuTicks(5, 0), CpuTicks(5, 0)) is None


def test_report_shows_headlines_and_specialisations(tmp_path):
    bench = SceneBench("s.toml", "Made-up <scene>", 10, 10, False)
    bench.runs = power_law("tracer", 0.01, 0.5) + power_law("mitsuba-stratified", 0.03, 0.5)
    bench.runs += power_law(AOV_RENDERER, 0.06, 0.5)
    bench.dispatch_seconds = {"kind": 1.0, "virtual": 1.1}
    scene = {"title": bench.title, "runs": [r.__dict__ for r in bench.runs]}
    scene["derived"] = derived(bench)
    special = {
        "name": "no shadow rays (lone sphere)",
        "scene": "sphere-one-light.toml",
        "spp": 16,
        "seconds_on": 0.1,
        "seconds_off": 0.2,
        "rays_on": 10,
        "rays_off": 20,
        "speedup": 2.0,
        "same_image": True,
    }
    record = {"bench": {"scenes": [scene], "specialisations": [special]}}
    headlines = dict(bench_plots(record)[0]["headlines"])
    assert headlines["throughput at 16 spp, tracer / Mitsuba anchor"] == "x3.00"
    assert headlines["throughput at 16 spp, tracer / AOV integrator"] == "x6.00"
    assert headlines["virtual dispatch / dispatch by kind (time)"] == "x1.100"
    suite, conform = synthetic_suite()
    html = render_html(build_report(suite, conform, tmp_path, bench=record))
    assert "What each specialisation buys" in html and "no shadow rays (lone sphere)" in html
    assert "Made-up &lt;scene&gt;" in html


def test_bench_of_named_scenes_times_them_only_at_the_reference_spp_asked(
    tmp_path, monkeypatch, capsys
):
    from pathlib import Path

    from harness.cli import main
    from harness.commands import bench as command

    asked = []

    def bench_scene(path, spps, reference_spp=4096, log=print):
        asked.append((Path(path).name, tuple(spps), reference_spp))
        seconds = {"tracer": 1.0, "mitsuba": 2.0}
        return SceneBench(
            str(path), "mine", 4, 3, False, process_seconds=seconds, reference_spp=reference_spp
        )

    monkeypatch.setattr(command, "bench_scene", bench_scene)
    monkeypatch.setattr(command, "specialisation_runs", lambda: pytest.fail("other scenes timed"))
    scene = tmp_path / "mine.toml"
    scene.write_text((Path(__file__).parents[2] / "scenes" / "sphere-one-light.toml").read_text())
    out = tmp_path / "bench.json"
    args = ["bench", str(scene), "--spp", "1", "--reference-spp", "16", "--json", str(out)]
    assert main(args) == 0
    assert asked == [("mine.toml", (1,), 16)]
    assert '"reference_spp": 16' in out.read_text()
    assert "specialisations: not timed" in capsys.readouterr().out
    assert main([*args[:-4], "--reference-spp", "15"]) == 2


def test_whole_process_runs_write_into_folders_of_their_own(tmp_path, monkeypatch):
    import tempfile
    from pathlib import Path

    from harness import bench

    outputs: list[Path] = []

    def run(args, **kwargs):
        out = Path(args[args.index("-o") + 1])
        assert not out.exists()
        out.write_bytes(b"image")
        outputs.append(out)

    monkeypatch.setattr(bench.subprocess, "run", run)
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    mine = tmp_path / "tracer-bench-tracer.npy"  # a file of someone else's, by the old name
    mine.write_bytes(b"mine")
    for _ in range(2):
        assert bench.whole_process_seconds(Path("s.toml"), "tracer") >= 0.0
    first, second = outputs
    assert first.parent != second.parent  # two benches at once never share a file
    assert all(tmp_path in o.parents and not o.parent.exists() for o in outputs)
    assert mine.read_bytes() == b"mine"
