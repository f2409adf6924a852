"""Output folders: claimed only when empty or the tool's own, by their manifest."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import pytest

from harness import output_dir
from harness.cli import main
from harness.commands import bench, conform
from harness.errors import UsageError
from harness.output_dir import MANIFEST, claim_folder

from .report_fixture import scene_result

SCENE = Path(__file__).parents[2] / "scenes" / "sphere-one-light.toml"


@pytest.fixture
def no_mitsuba(monkeypatch):
    """conform's per-scene work replaced by a synthetic result: no renderer needed."""
    monkeypatch.setattr(conform, "_judge", lambda task: scene_result("sphere", "ok", False))


def _tree(folder: Path) -> dict[str, tuple[bytes, int]]:
    return {
        str(p.relative_to(folder)): (p.read_bytes(), p.stat().st_mode)
        for p in sorted(folder.rglob("*"))
        if p.is_file()
    }


def _listed(folder: Path) -> set[str]:
    return set(json.loads((folder / MANIFEST).read_text())["files"])


def test_absent_and_empty_folders_are_claimed(tmp_path):
    (tmp_path / "empty").mkdir()
    for name in ("absent", "empty"):
        folder = claim_folder(tmp_path / name, "--report")
        folder.write_files({"a.txt": b"1", "sub/b.txt": b"2"}, "test")
        assert _listed(tmp_path / name) == {"a.txt", "sub/b.txt"}
        claim_folder(tmp_path / name, "--report")  # its own files only: accepted again


@pytest.mark.parametrize(
    ("plant", "named"),
    [
        (lambda d: (d / "scene.toml").write_text("mine"), "scene.toml"),
        (lambda d: (d / "sub").mkdir() or (d / "sub" / "notes").write_text("x"), "sub/notes"),
        (lambda d: (d / "index.html").write_text("edited"), "index.html"),
        (lambda d: (d / "link").symlink_to(SCENE), "link"),
    ],
    ids=["foreign-file", "foreign-in-subfolder", "listed-but-changed", "symlink"],
)
def test_a_folder_holding_files_of_others_is_refused_and_left_alone(tmp_path, plant, named):
    folder = tmp_path / "out"
    claim_folder(folder, "--report").write_files({"index.html": b"<p>", "b.json": b"{}"}, "t")
    plant(folder)
    before = _tree(folder)
    with pytest.raises(UsageError) as err:
        claim_folder(folder, "--report")
    message = str(err.value)
    assert message.startswith(f"--report {folder}: holds {named} (") and "\n" not in message
    assert _tree(folder) == before


def test_bench_report_appends_to_the_manifest(tmp_path, no_mitsuba, monkeypatch):
    assert main(["conform", str(SCENE), "--report", str(tmp_path)]) == 0
    record = {"schema": "x"}
    monkeypatch.setattr(bench, "bench_scene", lambda *a: None)
    monkeypatch.setattr(bench, "bench_record_scene", lambda b: record)
    monkeypatch.setattr(bench, "_print_scene", lambda r: None)
    monkeypatch.setattr(bench, "specialisation_runs", lambda: [])
    assert main(["bench", str(SCENE), "--spp", "1", "--report", str(tmp_path)]) == 0
    assert "bench.json" in _listed(tmp_path)
    claim_folder(tmp_path, "--report")  # still the tool's own folder


def test_the_manifest_must_be_ours(tmp_path):
    (tmp_path / MANIFEST).symlink_to(SCENE)
    with pytest.raises(UsageError, match="not a tracer manifest"):
        output_dir.claim_folder(tmp_path, "--report")


def test_a_file_of_others_arriving_during_the_run_is_not_replaced(tmp_path, monkeypatch):
    from harness.report import write_report

    from .report_fixture import synthetic_suite

    suite, record = synthetic_suite()
    folder = claim_folder(tmp_path, "--report")  # at the start of the run
    (tmp_path / "index.html").write_text("theirs")  # while it renders
    with pytest.raises(UsageError, match="holds index.html"):
        write_report(suite, record, folder)
    assert (tmp_path / "index.html").read_text() == "theirs"


def test_files_another_command_added_meanwhile_stay_listed(tmp_path):
    early = claim_folder(tmp_path, "--report")  # a long bench claims the folder first
    claim_folder(tmp_path, "--json").write_files({"hard-cases.json": b"{}"}, "hardcases")
    early.write_files({"bench.json": b"{}"}, "bench")
    assert _listed(tmp_path) == {"hard-cases.json", "bench.json"}
    claim_folder(tmp_path, "--report")


def test_a_json_file_into_a_folder_of_others_replaces_only_its_own(tmp_path):
    from harness.output_file import write_output_file

    write_output_file(tmp_path / "r.json", b"1", "t", "--json")  # recorded in the manifest
    (tmp_path / "a.png").write_bytes(b"theirs")  # then someone else's file arrives
    write_output_file(tmp_path / "r.json", b"2", "t", "--json")
    assert (tmp_path / "r.json").read_bytes() == b"2"
    with pytest.raises(UsageError, match="a.png: exists and tracer did not write it"):
        write_output_file(tmp_path / "a.png", b"3", "t", "--json")
    assert (tmp_path / "a.png").read_bytes() == b"theirs"
    assert _listed(tmp_path) == {"r.json"}


def test_a_manifest_naming_files_outside_its_folder_is_not_ours(tmp_path):
    victim = tmp_path / "victim.txt"
    victim.write_text("theirs")
    folder = tmp_path / "out"
    claim_folder(folder, "--report").write_files({"a.txt": b"1"}, "w")
    manifest = json.loads((folder / MANIFEST).read_text())
    size, digest = victim.stat().st_size, hashlib.sha256(victim.read_bytes()).hexdigest()
    manifest["files"]["../victim.txt"] = {"writer": "w", "versions": [[size, digest]]}
    (folder / MANIFEST).write_text(json.dumps(manifest))
    with pytest.raises(UsageError, match="not a tracer manifest"):
        claim_folder(folder, "--report").remove_stale("w", set())
    assert victim.read_text() == "theirs"
