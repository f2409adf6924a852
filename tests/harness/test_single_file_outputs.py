"""Single-file outputs (`-o`, `--json`) replace only a file the tool wrote there.

One test per command that writes a file under a name the user gives: a file of
others there is refused with exit 2 and one line, before the work, and is left
as it was; the same command run twice replaces what it wrote the first time.
Only `main` functions are called, so each test fails on the code before the
rule (which replaced the file) by what it asserts.
"""

from __future__ import annotations

import json
import multiprocessing
from pathlib import Path

import pytest

from harness import mesh_scaling
from harness.cli import main
from harness.commands import bench, conform
from harness.digests import __main__ as digests_main
from harness.hardcases import __main__ as hardcases_main

from .report_fixture import scene_result

SCENE = Path(__file__).parents[2] / "scenes" / "sphere-one-light.toml"
TINY = SCENE.read_text().replace("width = 161", "width = 8").replace("height = 121", "height = 6")
MESH_OBJECT = '\n[[objects]]\ntype = "mesh"\nfile = "m.obj"\nmaterial = "red"\n'
MANIFEST = ".tracer-manifest.json"
THEIRS = b"someone's file"
NOT_OURS = (
    "exists and tracer did not write it (it is not in the .tracer-manifest.json beside it);"
    " remove it or choose another name"
)


def _scene(folder: Path) -> Path:
    scene = folder / "s.toml"
    scene.write_text(TINY + MESH_OBJECT)
    (folder / "m.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    return scene


def _no_work(monkeypatch) -> None:
    """Every command's long work fails the test: a refusal must come before it."""
    import tracer

    monkeypatch.setattr(tracer, "render", lambda *a, **k: pytest.fail("rendered first"))
    monkeypatch.setattr(conform, "_judge", lambda task: pytest.fail("conformed first"))
    monkeypatch.setattr(bench, "bench_scene", lambda *a: pytest.fail("benchmarked first"))
    monkeypatch.setattr(hardcases_main, "run_all", lambda **k: pytest.fail("measured first"))
    monkeypatch.setattr(mesh_scaling, "measure", lambda *a: pytest.fail("measured first"))


def _run(command: str, scene: Path, out: Path) -> int:
    """The command `command` writing `out`, with the status its `main` returns."""
    if command == "hardcases --json":
        return hardcases_main.main(["--json", str(out), "--no-mitsuba"])
    if command == "mesh_scaling --json":
        return mesh_scaling.main(["--json", str(out), "--no-mitsuba"])
    args = {
        "render -o": ["render", str(scene), "-o", str(out)],
        "conform --json": ["conform", str(scene), "--json", str(out)],
        "bench --json": ["bench", str(scene), "--spp", "1", "--json", str(out)],
        "export -o": ["export", str(scene), "-o", str(out)],
    }[command]
    return main(args)


CASES = [
    ("render -o", "out.png", "-o"),
    ("conform --json", "r.json", "--json"),
    ("bench --json", "b.json", "--json"),
    ("export -o", "e.xml", "-o"),
    ("export -o", "e_obj001_mesh.ply", "-o"),  # the PLY file it writes beside the XML
    ("hardcases --json", "hard.json", "--json"),
    ("mesh_scaling --json", "m.json", "--json"),
]


@pytest.mark.parametrize(("command", "name", "option"), CASES, ids=[c[1] for c in CASES])
def test_a_file_of_others_is_refused_before_the_work(
    tmp_path, monkeypatch, capsys, command, name, option
):
    _no_work(monkeypatch)
    scene = _scene(tmp_path)
    theirs = tmp_path / name
    theirs.write_bytes(THEIRS)
    out = tmp_path / "e.xml" if command == "export -o" else theirs
    assert _run(command, scene, out) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.endswith(f": {option} {theirs}: {NOT_OURS}\n"), err
    assert theirs.read_bytes() == THEIRS
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted({"s.toml", "m.obj", name})


def test_a_file_tracer_wrote_but_someone_edited_is_refused(tmp_path, capsys):
    out = tmp_path / "out.npy"
    args = ["render", str(_scene(tmp_path)), "-o", str(out)]
    assert main(args) == 0
    out.write_bytes(out.read_bytes() + b"edited")
    capsys.readouterr()
    assert main(args) == 2
    assert capsys.readouterr().err == (
        f"tracer: error: -o {out}: changed since tracer wrote it;"
        " remove it or choose another name\n"
    )
    assert out.read_bytes().endswith(b"edited")


def test_a_link_at_the_output_is_refused_and_kept(tmp_path, capsys):
    target = tmp_path / "theirs.png"
    target.write_bytes(THEIRS)
    link = tmp_path / "out.png"
    link.symlink_to(target)
    assert main(["render", str(_scene(tmp_path)), "-o", str(link)]) == 2
    assert NOT_OURS in capsys.readouterr().err
    assert link.is_symlink() and target.read_bytes() == THEIRS


def test_each_command_twice_in_a_row_replaces_its_own_file(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(conform, "_judge", lambda task: scene_result("sphere", "ok", False))
    scene = _scene(tmp_path)
    for command, name in [("render -o", "out.npy"), ("conform --json", "r.json")]:
        for _ in range(2):
            assert _run(command, scene, tmp_path / name) == 0, capsys.readouterr().err
    listed = json.loads((tmp_path / MANIFEST).read_text())["files"]
    assert set(listed) == {"out.npy", "r.json"}
    assert listed["out.npy"]["writer"] == "tracer render -o"


def test_a_file_of_others_arriving_during_the_render_is_kept(tmp_path, monkeypatch, capsys):
    import tracer

    out = tmp_path / "out.npy"
    real = tracer.render

    def render_while_someone_writes(*args, **kwargs):
        out.write_bytes(THEIRS)  # after the check, before the rename
        return real(*args, **kwargs)

    monkeypatch.setattr(tracer, "render", render_while_someone_writes)
    assert main(["render", str(_scene(tmp_path)), "-o", str(out), "--spp", "1"]) == 2
    assert NOT_OURS in capsys.readouterr().err
    assert out.read_bytes() == THEIRS


def test_digests_update_replaces_only_a_digest_file(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(digests_main, "scan", lambda *a: pytest.fail("rendered first"))
    theirs = tmp_path / "notes.json"
    theirs.write_bytes(b'{"format": 1}')
    args = ["--update", "--reason", "r", "--file", str(theirs), "--scene", "blend"]
    assert digests_main.main(args) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "not a digest file" in err
    assert theirs.read_bytes() == b'{"format": 1}'


WRITES_PER_PROCESS = 25


def _write_many(folder: str, tag: str) -> None:
    from harness.output_file import write_output_file

    for i in range(WRITES_PER_PROCESS):
        write_output_file(Path(folder) / f"{tag}{i}.json", b"{}", tag, "--json")


def test_two_processes_writing_into_one_folder_both_stay_listed(tmp_path):
    context = multiprocessing.get_context("fork")
    procs = [context.Process(target=_write_many, args=(str(tmp_path), t)) for t in "ab"]
    for p in procs:
        p.start()
    for p in procs:
        p.join(60)
    assert [p.exitcode for p in procs] == [0, 0]
    listed = set(json.loads((tmp_path / MANIFEST).read_text())["files"])
    assert listed == {f"{t}{i}.json" for t in "ab" for i in range(WRITES_PER_PROCESS)}


def test_compare_json_onto_a_file_of_others_is_refused_before_the_work(tmp_path, capsys):
    import numpy as np

    images = [tmp_path / "a.npy", tmp_path / "b.npy"]
    for path in images:
        np.save(path, np.full((8, 8, 3), 0.5, np.float32))
    theirs = tmp_path / "c.json"
    theirs.write_bytes(THEIRS)
    assert main(["compare", *map(str, images), "--json", str(theirs)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.endswith(f": --json {theirs}: {NOT_OURS}\n"), err
    assert theirs.read_bytes() == THEIRS
    theirs.unlink()
    assert main(["compare", *map(str, images), "--json", str(theirs)]) == 0
    assert main(["compare", *map(str, images), "--json", str(theirs)]) == 0  # its own file
