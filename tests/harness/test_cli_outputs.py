"""The commands' outputs: never a file of others, never an input, checked before the work.

Only `harness.cli.main` and functions the baseline has are imported, so that
each test fails on a6165c1 by what it asserts.
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path

import pytest

from harness.cli import build_parser, main
from harness.commands import bench, conform
from harness.hardcases import __main__ as hardcases_main
from harness.hardcases.record import CaseRecord
from harness.hardcases.registry import Run

from .report_fixture import scene_result

SCENE = Path(__file__).parents[2] / "scenes" / "sphere-one-light.toml"
MANIFEST = ".tracer-manifest.json"


@pytest.fixture
def no_mitsuba(monkeypatch):
    """conform's per-scene work replaced by a synthetic result: no renderer needed."""
    monkeypatch.setattr(conform, "_judge", lambda task: scene_result("sphere", "ok", False))


def _listed(folder: Path) -> set[str]:
    return set(json.loads((folder / MANIFEST).read_text())["files"])


def test_the_report_folder_is_never_moved_aside_nor_deleted(tmp_path, no_mitsuba, capsys):
    folder = tmp_path / "scenes"
    folder.mkdir()
    scene = folder / "s.toml"
    scene.write_bytes(SCENE.read_bytes())
    assert main(["conform", str(scene), "--report", str(folder)]) == 2
    err = capsys.readouterr().err
    assert err == (
        f"tracer: error: --report {folder}: holds s.toml (not in its manifest); tracer writes"
        " only into an empty folder or one of its own\n"
    )
    assert scene.read_bytes() == SCENE.read_bytes() and sorted(folder.iterdir()) == [scene]


def test_a_file_given_as_the_report_folder_is_refused(tmp_path, no_mitsuba, capsys):
    mine = tmp_path / "notes.txt"
    mine.write_text("mine")
    assert main(["conform", str(SCENE), "--report", str(mine)]) == 2
    assert capsys.readouterr().err == f"tracer: error: --report {mine}: is a file, not a folder\n"
    assert mine.read_text() == "mine"


def test_bench_report_is_refused_before_any_benchmark(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(bench, "bench_scene", lambda *a: pytest.fail("benchmarked first"))
    (tmp_path / "mine.txt").write_text("mine")
    assert main(["bench", str(SCENE), "--spp", "1", "--report", str(tmp_path)]) == 2
    assert "holds mine.txt (not in its manifest)" in capsys.readouterr().err
    assert [p.name for p in tmp_path.iterdir()] == ["mine.txt"]


def test_report_folder_and_its_files_follow_the_umask(tmp_path, no_mitsuba):
    old = os.umask(0o022)
    try:
        assert main(["conform", str(SCENE), "--report", str(tmp_path / "r")]) == 0
    finally:
        os.umask(old)
    modes = {p.name: p.stat().st_mode & 0o777 for p in [tmp_path / "r", *tmp_path.rglob("r/**/*")]}
    assert modes["r"] == modes["images"] == 0o755
    assert {m for name, m in modes.items() if name not in ("r", "images")} == {0o644}


def _hard_cases(mitsuba: bool = True, on_record=None) -> Run:
    figures = {"tracer": 0.0, "tutorial": 0.625}  # as expected.EXPECTED has it
    record = CaseRecord("far-sphere-1e3", "s", "t", "m", "u", figures)
    if on_record:
        on_record(record)
    return Run((record,), None, None)


def _conform_options() -> set[str]:
    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    return {o for a in sub.choices["conform"]._actions for o in a.option_strings}


def _make_conform(report: Path) -> int:
    """The Makefile's conform target: the hard-case table into the folder, then the report."""
    hard = report / "hard-cases.json"
    hard_status = hardcases_main.main(["--json", str(hard), "--no-mitsuba"])
    args = ["conform", str(SCENE), "--report", str(report)]
    if "--hard-cases" in _conform_options():
        args += ["--hard-cases", str(hard)]  # the target names it where conform takes it
    return main(args) or hard_status


def test_make_conform_twice_in_a_row_passes(tmp_path, monkeypatch, no_mitsuba):
    monkeypatch.setattr(hardcases_main, "run_all", _hard_cases)
    report = tmp_path / "reports" / "latest"
    assert _make_conform(report) == 0
    first = _listed(report)
    assert {"hard-cases.json", "index.html", "results.json"} <= first
    assert _make_conform(report) == 0
    assert _listed(report) == first
    assert "far-sphere-1" in (report / "index.html").read_text()  # the table was shown


def test_a_stale_temporary_of_a_killed_run_does_not_block_the_folder(tmp_path, no_mitsuba):
    assert main(["conform", str(SCENE), "--report", str(tmp_path)]) == 0
    left = tmp_path / "images" / f".x.png.tracer-tmp.{os.getpid() + 10**6}.abc123.png"
    left.write_bytes(b"half")
    assert main(["conform", str(SCENE), "--report", str(tmp_path)]) == 0


TINY = SCENE.read_text().replace("width = 161", "width = 8").replace("height = 121", "height = 6")
MESH_OBJECT = '\n[[objects]]\ntype = "mesh"\nfile = "m.obj"\nmaterial = "red"\n'


def _workspace(tmp_path: Path, scene_name: str = "s.toml") -> tuple[Path, Path]:
    scene, mesh = tmp_path / scene_name, tmp_path / "m.obj"
    scene.write_text(TINY + MESH_OBJECT)
    mesh.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    return scene, mesh


def _snapshot(folder: Path) -> dict[str, tuple[bytes, int]]:
    return {
        str(p): (p.read_bytes() if p.is_file() else b"", os.lstat(p).st_mode)
        for p in sorted(folder.rglob("*"))
    }


def _one_line_error(capsys) -> str:
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("tracer: error: ")
    return err.strip()


@pytest.mark.parametrize("how", ["scene-by-name", "symlink-to-scene", "hard-link-to-mesh"])
def test_render_never_overwrites_an_input(tmp_path, capsys, how):
    if how == "scene-by-name":  # a scene file named like an image: `render x.npy -o x.npy`
        scene, _ = _workspace(tmp_path, "x.npy")
        out = scene
    else:
        scene, mesh = _workspace(tmp_path)
        out = tmp_path / "out.npy"
        if how == "symlink-to-scene":
            out.symlink_to(scene)
        else:
            os.link(mesh, out)
    before = _snapshot(tmp_path)
    assert main(["render", str(scene), "-o", str(out)]) == 2
    assert f"-o {out}: is an input of this run" in _one_line_error(capsys)
    assert _snapshot(tmp_path) == before


def test_conform_json_never_overwrites_the_scene(tmp_path, no_mitsuba, capsys):
    scene, _ = _workspace(tmp_path)
    before = _snapshot(tmp_path)
    assert main(["conform", str(scene), "--json", str(scene)]) == 2
    assert f"--json {scene}: is an input of this run" in _one_line_error(capsys)
    assert _snapshot(tmp_path) == before


def test_bench_json_never_overwrites_a_mesh_and_says_so_first(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(bench, "bench_scene", lambda *a: pytest.fail("benchmarked first"))
    scene, mesh = _workspace(tmp_path)
    before = _snapshot(tmp_path)
    assert main(["bench", str(scene), "--spp", "1", "--json", str(mesh)]) == 2
    assert f"--json {mesh}: is an input of this run" in _one_line_error(capsys)
    assert _snapshot(tmp_path) == before


@pytest.mark.parametrize(
    ("output", "message"),
    [
        ("folder.png", "is a folder, not a file"),
        ("notes.txt/out.png", "notes.txt is a file, not a folder"),
        ("a" * 252 + ".png", "too long"),
    ],
    ids=["a-folder", "under-a-file", "name-too-long"],
)
def test_render_checks_its_output_before_rendering(tmp_path, monkeypatch, capsys, output, message):
    import tracer

    monkeypatch.setattr(tracer, "render", lambda *a, **k: pytest.fail("rendered first"))
    (tmp_path / "folder.png").mkdir()
    (tmp_path / "notes.txt").write_text("mine")
    before = _snapshot(tmp_path)
    assert main(["render", str(SCENE), "-o", str(tmp_path / output)]) == 2
    assert message in _one_line_error(capsys)
    assert _snapshot(tmp_path) == before


def test_a_full_disk_is_one_line_the_old_image_kept(tmp_path, monkeypatch, capsys):
    import errno

    import tracer

    def full(image, path):
        path.write_bytes(b"half")
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    out = tmp_path / "out.npy"
    scene, _ = _workspace(tmp_path)
    assert main(["render", str(scene), "-o", str(out)]) == 0  # the old image, the tool's own
    old = out.read_bytes()
    capsys.readouterr()
    monkeypatch.setitem(tracer.image_io._WRITERS, ".npy", full)
    assert main(["render", str(scene), "-o", str(out)]) == 2
    assert "out.npy: cannot write: No space left on device" in _one_line_error(capsys)
    assert out.read_bytes() == old
    assert [p.name for p in tmp_path.glob(".*")] == [MANIFEST]


def test_conform_json_is_checked_before_rendering(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(conform, "_judge", lambda task: pytest.fail("rendered first"))
    (tmp_path / "r.json").mkdir()
    assert main(["conform", str(SCENE), "--json", str(tmp_path / "r.json")]) == 2
    assert "is a folder, not a file" in _one_line_error(capsys)


def test_conform_json_inside_the_report_folder_is_refused(tmp_path, no_mitsuba, capsys):
    report = tmp_path / "r"
    args = ["conform", str(SCENE), "--report", str(report), "--json", str(report / "x.json")]
    assert main(args) == 2
    assert "the --report folder has its results.json" in _one_line_error(capsys)
