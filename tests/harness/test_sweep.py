"""`tracer sweep --generate N` (issue 26): a generated population through conform --store."""

from __future__ import annotations

import json

from harness.cli import main


def test_a_sweep_prints_its_seed_judges_its_scenes_and_resumes(tmp_path, capsys):
    out = tmp_path / "sweep"
    assert main(["sweep", "--generate", "1", "--seed", "11", "--out", str(out)]) == 0
    first = capsys.readouterr().out
    assert first.splitlines()[0] == f"seed 11 (profile small, 1 scenes): {out / 'scenes'}"
    assert "1 passed, 0 failed" in first
    report = tmp_path / "report"
    assert (
        main(
            ["sweep", "--generate", "2", "--seed", "11", "--out", str(out), "--report", str(report)]
        )
        == 0
    )
    second = capsys.readouterr().out
    assert f"store {out / 'store'}: 1 scenes already judged there" in second
    assert second.count("(stored)") == 1 and "2 passed, 0 failed" in second
    scenes = json.loads((report / "results.json").read_text())["scenes"]
    assert [s["path"].rsplit("/", 1)[-1] for s in scenes] == ["scene-0000.toml", "scene-0001.toml"]


def test_a_sweep_refuses_a_bad_count_or_profile(tmp_path, capsys):
    assert main(["sweep", "--generate", "0", "--out", str(tmp_path / "s")]) == 2
    assert "--generate: expected a positive count, got 0" in capsys.readouterr().err
    assert (
        main(["sweep", "--generate", "1", "--profile", "huge", "--out", str(tmp_path / "s")]) == 2
    )
    assert "--profile: expected one of" in capsys.readouterr().err
    assert not (tmp_path / "s").exists()
