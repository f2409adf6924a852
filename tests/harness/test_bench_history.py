"""Bench history (issue 23): every bench adds its record; `--compare` tests each change;
the report plots the speed-ups over commits. Made-up timings: no renderer needed."""

from __future__ import annotations

import json
import sys
import types
from pathlib import Path

import pytest

from harness.bench_compare import NOISE_FACTOR, Change, compare_records, welch_p
from harness.bench_history import machine_key, resolve
from harness.bench_records import Run, SceneBench
from harness.cli import main
from harness.errors import UsageError
from harness.output_dir import MANIFEST
from harness.report import build_report, render_html

from .report_fixture import synthetic_suite

SCENE = Path(__file__).parents[2] / "scenes" / "sphere-one-light.toml"


def _fake_bench(monkeypatch, tracer_seconds: list[float], called: list | None = None) -> None:
    """`tracer bench` with made-up runs: the tracer's timed calls are `tracer_seconds`."""
    from harness.commands import bench as command

    def bench_scene(path, spps, reference_spp=4096, log=print):
        if called is not None:
            called.append(path)
        b = SceneBench(str(path), "made up", 4, 3, False, reference_spp=reference_spp)
        median = sorted(tracer_seconds)[len(tracer_seconds) // 2]
        mitsuba = [0.2, 0.21, 0.19]
        for spp in spps:
            b.runs.append(Run("tracer", spp, spp, median, tuple(tracer_seconds), None,
                              0.01, 0.1, 0.99, 100, 12))  # fmt: skip
            b.runs.append(Run("mitsuba-stratified", spp, spp, 0.2, tuple(mitsuba), 0.5,
                              0.01, 0.1, 0.99, None, 12))  # fmt: skip
        b.process_seconds = {"tracer": 0.5, "mitsuba": 3.0}
        return b

    monkeypatch.setattr(command, "bench_scene", bench_scene)
    reference = types.ModuleType("reference")
    reference.variant_and_version = lambda: ("llvm_ad_rgb", "3.9.1")
    monkeypatch.setitem(sys.modules, "reference", reference)


def _records(history: Path) -> list[Path]:
    (machine,) = [p for p in history.iterdir() if p.is_dir()]
    found = [p for p in machine.glob("*.json") if p.name != MANIFEST]
    return sorted(found, key=lambda p: p.stat().st_mtime_ns)


def test_every_bench_adds_its_record_and_compare_calls_a_slowdown(tmp_path, monkeypatch, capsys):
    history = tmp_path / "history"
    bench = ["bench", str(SCENE), "--spp", "1", "--history", str(history)]
    _fake_bench(monkeypatch, [0.100, 0.101, 0.099])
    assert main(bench) == 0
    _fake_bench(monkeypatch, [0.150, 0.152, 0.149])
    assert main(bench) == 0
    first, second = _records(history)
    listed = json.loads((first.parent / MANIFEST).read_text())
    assert {first.name, second.name} <= set(json.dumps(listed).split('"'))
    capsys.readouterr()
    assert main(["bench", "--compare", str(first), str(second)]) == 1
    out = capsys.readouterr().out
    row = next(line for line in out.splitlines() if " tracer " in f" {line} ")
    assert row.split()[-1] == "slower" and "1.500" in row
    assert "1 slower" in out
    assert main(["bench", "--compare", str(second), str(second)]) == 0


def test_a_history_folder_holding_other_files_is_refused_before_the_bench(
    tmp_path, monkeypatch, capsys
):
    called: list = []
    _fake_bench(monkeypatch, [0.1, 0.1, 0.1], called)
    history = tmp_path / "history"
    assert main(["bench", str(SCENE), "--spp", "1", "--history", str(history)]) == 0
    (machine,) = [p for p in history.iterdir() if p.is_dir()]
    (machine / "mine.txt").write_text("not the tool's")
    called.clear()
    assert main(["bench", str(SCENE), "--spp", "1", "--history", str(history)]) == 2
    assert called == [] and "mine.txt" in capsys.readouterr().err


def test_no_history_writes_none(tmp_path, monkeypatch):
    _fake_bench(monkeypatch, [0.1, 0.1, 0.1])
    monkeypatch.setenv("TRACER_BENCH_HISTORY", str(tmp_path / "h"))
    assert main(["bench", str(SCENE), "--spp", "1", "--no-history"]) == 0
    assert not (tmp_path / "h").exists()
    assert main(["bench", str(SCENE), "--spp", "1"]) == 0  # the environment's folder
    assert len(_records(tmp_path / "h")) == 1


def test_welch_separates_clear_changes_from_noise():
    assert welch_p([1.0, 1.01, 0.99], [1.5, 1.51, 1.49]) < 0.001
    assert welch_p([1.0, 1.2, 0.8], [1.05, 0.85, 1.25]) > 0.5
    assert welch_p([1.0], [2.0, 2.1]) is None


def test_a_significant_change_under_the_noise_factor_is_the_same():
    small = 1 + NOISE_FACTOR / 2
    assert Change("s", "tracer", 1, 1.0, small, 1e-9).verdict == "same"
    assert Change("s", "tracer", 1, 1.0, 1 + 2 * NOISE_FACTOR, 1e-9).verdict == "slower"
    assert Change("s", "tracer", 1, 1.0, 0.5, 1e-9).verdict == "faster"
    assert Change("s", "tracer", 1, 1.0, 0.5, 0.2).verdict == "same"


def _record(commit: str, created: str, ratio: float) -> dict:
    """The parts of a bench record `compare_records` reads."""
    run = {"renderer": "tracer", "spp": 16, "seconds": 1.0 / ratio, "seconds_all": [1.0 / ratio]}
    scene = {
        "path": "scenes/x.toml",
        "title": "X <scene>",
        "runs": [run],
        "derived": {"throughput": {"16": {"ratio": ratio}},
                    "equal_error": {"0.01": {"speedup": 2 * ratio}}},
    }  # fmt: skip
    machine = {"cpu": "Test CPU", "cores": 2, "system": "Linux", "python": "3.11"}
    env = {"git_commit": commit, "machine": machine}
    return {"created": created, "environment": env, "bench": {"scenes": [scene]}}


def test_a_commit_names_its_latest_record_in_the_history(tmp_path, monkeypatch, capsys):
    history = tmp_path / "history"
    bench = ["bench", str(SCENE), "--spp", "1", "--history", str(history)]
    for seconds in ([0.1] * 3, [0.2] * 3):
        _fake_bench(monkeypatch, seconds)
        assert main(bench) == 0
    first, second = _records(history)
    commit = json.loads(second.read_text())["environment"]["git_commit"] or "unknown"
    assert resolve(commit[:7], history).path == second
    assert machine_key(json.loads(first.read_text())["environment"]) == first.parent.name
    capsys.readouterr()
    assert main(["bench", "--history", str(history), "--compare", str(first), commit[:7]]) == 1
    assert f"commit {commit[:12]}" in capsys.readouterr().out


def test_the_report_plots_each_scene_over_commits(tmp_path, monkeypatch):
    history = tmp_path / "history"
    bench = ["bench", str(SCENE), "--spp", "1", "--history", str(history)]
    for seconds in ([0.1] * 3, [0.08] * 3, [0.05] * 3):
        _fake_bench(monkeypatch, seconds)
        assert main(bench) == 0
    from harness.history_plot import read_history

    plots = read_history(history)
    assert [p["benches"] for p in plots] == [3]
    suite, conform = synthetic_suite()
    html = render_html(build_report(suite, conform, tmp_path, bench_history=plots))
    assert "Over commits" in html and "made up on " in html
    assert html.count("<polyline") >= 1 and "throughput x at 1 spp" in html


def test_conform_refuses_a_bench_history_that_is_not_a_folder(tmp_path, capsys):
    args = ["conform", str(SCENE), "--report", str(tmp_path / "r")]
    assert main([*args, "--bench-history", str(tmp_path / "none")]) == 2
    assert "--bench-history" in capsys.readouterr().err


def test_compare_of_a_name_neither_file_nor_commit_is_refused(tmp_path):
    with pytest.raises(UsageError, match="neither a bench JSON file nor a commit"):
        resolve("nope", tmp_path)


def test_compare_records_keeps_the_timings_both_have():
    a, b = _record("a", "t", 2.0), _record("b", "t", 4.0)
    b["bench"]["scenes"][0]["runs"].append({"renderer": "x", "spp": 1, "seconds": 1.0,
                                            "seconds_all": [1.0]})  # fmt: skip
    (change,) = compare_records(a, b)
    assert change.renderer == "tracer" and change.ratio == pytest.approx(0.5)
