"""Results stores (issue 26): conform --store keeps each scene's result, a run resumes
from it, and `tracer report STORE...` merges shards into the report of the whole suite."""

from __future__ import annotations

import hashlib
import json
import re
import shutil
from pathlib import Path

import pytest

from harness.cli import main
from harness.commands import conform as conform_command

SCENES = Path(__file__).parents[2] / "scenes"
# Small copies of suite scenes: their 1024-spp references take a second each.
NAMES = ("sphere-one-light", "plane-floor", "blend")


@pytest.fixture
def suite(tmp_path: Path) -> Path:
    folder = tmp_path / "suite"
    folder.mkdir()
    for name in NAMES:
        text = (SCENES / f"{name}.toml").read_text()
        text = re.sub(r"(?m)^width = \d+", "width = 40", text)
        text = re.sub(r"(?m)^height = \d+", "height = 30", text)
        (folder / f"{name}.toml").write_text(re.sub(r"(?m)^spp = \d+", "spp = 16", text))
    return folder


def _scenes(report: Path) -> list[dict]:
    """The report's scene records without what differs between two runs of one scene."""
    out = []
    for s in json.loads((report / "results.json").read_text())["scenes"]:
        out.append({k: v for k, v in s.items() if k not in ("seconds", "reference_cached")})
    return out


def _images(report: Path) -> dict[str, str]:
    return {
        p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in (report / "images").iterdir()
    }


def test_two_shards_merge_into_the_report_of_the_whole_suite(suite, tmp_path, capsys):
    whole, merged = tmp_path / "whole", tmp_path / "merged"
    assert main(["conform", str(suite), "--report", str(whole)]) == 0
    for i in (1, 2):
        assert (
            main(["conform", str(suite), "--shard", f"{i}/2", "--store", str(tmp_path / f"s{i}")])
            == 0
        )
    capsys.readouterr()
    assert main(["report", str(tmp_path / "s1"), str(tmp_path / "s2"), "-o", str(merged)]) == 0
    assert "3 scenes from 2 stores: 3 passed, 0 failed" in capsys.readouterr().out
    assert _scenes(merged) == _scenes(whole)
    assert _images(merged) == _images(whole) and len(_images(whole)) == 7 * len(NAMES)


def test_a_run_resumes_from_its_store_without_rendering_again(suite, tmp_path, capsys, monkeypatch):
    store = tmp_path / "store"
    assert main(["conform", str(suite), "--shard", "1/2", "--store", str(store)]) == 0
    first = sorted(p.name for p in (store / "scenes").iterdir())
    rendered = []
    real = conform_command.conform_scene
    monkeypatch.setattr(
        conform_command,
        "conform_scene",
        lambda scene, **kw: rendered.append(scene.path.name) or real(scene, **kw),
    )
    capsys.readouterr()
    assert (
        main(["conform", str(suite), "--store", str(store), "--report", str(tmp_path / "r")]) == 0
    )
    out = capsys.readouterr().out
    assert f"store {store}: {len(first) // 2} scenes already judged there" in out
    assert out.count("(stored)") == len(first) // 2
    assert len(rendered) == len(NAMES) - len(first) // 2  # only the other shard's scenes
    assert "3 passed, 0 failed" in out
    assert len(list((store / "scenes").glob("*.json"))) == len(NAMES)


def test_a_changed_scene_is_judged_again(suite, tmp_path, capsys):
    store = tmp_path / "store"
    one = suite / "blend.toml"
    assert main(["conform", str(one), "--store", str(store)]) == 0
    one.write_text(one.read_text().replace("spp = 16", "spp = 9"))
    capsys.readouterr()
    assert main(["conform", str(one), "--store", str(store)]) == 0
    assert "already judged" not in capsys.readouterr().out
    assert len(list((store / "scenes").glob("*.json"))) == 2
    # Both runs of blend.toml are in the store: the report shows the newest, and says so.
    assert main(["report", str(store), "-o", str(tmp_path / "r")]) == 0
    assert "2 stored runs; reporting the newest" in capsys.readouterr().err
    [scene] = json.loads((tmp_path / "r" / "results.json").read_text())["scenes"]
    assert scene["spp"] == 9


def test_bad_stores_are_refused_in_one_line(suite, tmp_path, capsys):
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("mine")
    assert main(["conform", str(suite / "blend.toml"), "--store", str(foreign)]) == 2
    assert "notes.txt" in capsys.readouterr().err
    assert (foreign / "notes.txt").read_text() == "mine"
    assert main(["report", str(foreign), "-o", str(tmp_path / "r")]) == 2
    assert "not a results store" in capsys.readouterr().err
    store = tmp_path / "store"
    assert main(["conform", str(suite / "blend.toml"), "--store", str(store)]) == 0
    entry = next((store / "scenes").glob("*.json"))
    shutil.copy(entry, tmp_path / "copy.json")
    entry.write_text("{ not json")
    capsys.readouterr()
    assert main(["report", str(store), "-o", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and f"{entry}: not a stored scene result" in err[0]


def test_a_scene_that_could_not_be_judged_is_not_stored(suite, tmp_path, capsys, monkeypatch):
    def broken(scene, **kw):
        raise RuntimeError("a bug of ours")

    monkeypatch.setattr(conform_command, "conform_scene", broken)
    store = tmp_path / "store"
    assert main(["conform", str(suite / "blend.toml"), "--store", str(store)]) == 3
    assert not list((store / "scenes").glob("*.json"))  # the next run judges it again
    monkeypatch.undo()
    capsys.readouterr()
    assert main(["conform", str(suite / "blend.toml"), "--store", str(store)]) == 0
    assert "already judged" not in capsys.readouterr().out
