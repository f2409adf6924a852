"""Hostile output paths: exit 0 or 2, never a traceback, and nothing of others changed.

Each example builds a fresh folder holding a tiny scene and its mesh, files
and folders of others, symlinks to the inputs and to a file outside, a hard
link to the mesh; then it gives `render -o`, `conform --json` or
`conform --report` a generated path: one of those, a path under a file, an
overlong name, a name with a newline or an ANSI escape. Every file, link and
folder that existed before must keep its bytes, target and mode, the file
named as `-o` / `--json` included (none of them was written by tracer: it is
refused); no temporary may be left; a refusal is one line on stderr (names quoted).
conform's per-scene work is a synthetic result, so no Mitsuba render runs.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from harness.cli import main
from harness.commands import conform

from .report_fixture import scene_result

SCENE = Path(__file__).parents[2] / "scenes" / "sphere-one-light.toml"
TINY = SCENE.read_text().replace("width = 161", "width = 8").replace("height = 121", "height = 6")
MESH_OBJECT = '\n[[objects]]\ntype = "mesh"\nfile = "m.obj"\nmaterial = "red"\n'
# Bounded for CI: each example is a few milliseconds of rendering and writing.
EXAMPLES = 50

EXISTING = [
    "s.toml",
    "m.obj",
    "other.png",
    "notes.txt",
    "foreign",
    "foreign/keep.txt",
    "in_link.npy",
    "mesh_link.png",
    "out_link.png",
    "hard.npy",
    "ours.json",
]
FOLDERS = ["", "foreign/", "notes.txt/", "missing/", "missing/deeper/", "../outside/"]
SUFFIXES = [".png", ".npy", ".exr", ".json", ".txt", ""]


def _build(root: Path) -> Path:
    work, outside = root / "work", root / "outside"
    work.mkdir()
    outside.mkdir()
    (outside / "target.png").write_bytes(b"theirs, outside")
    (work / "s.toml").write_text(TINY + MESH_OBJECT)
    (work / "m.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    (work / "other.png").write_bytes(b"someone's picture")
    (work / "notes.txt").write_text("someone's notes")
    (work / "ours.json").write_text("{}")
    (work / "foreign").mkdir()
    (work / "foreign" / "keep.txt").write_text("keep")
    (work / "in_link.npy").symlink_to("s.toml")
    (work / "mesh_link.png").symlink_to("m.obj")
    (work / "out_link.png").symlink_to(outside / "target.png")
    os.link(work / "m.obj", work / "hard.npy")
    os.chmod(work / "notes.txt", 0o640)
    return work


def _snapshot(root: Path) -> dict[str, tuple]:
    state = {}
    for dirpath, dirnames, filenames in os.walk(root):
        for name in dirnames + filenames:
            p = Path(dirpath) / name
            st = os.lstat(p)
            if p.is_symlink():
                state[str(p)] = ("link", os.readlink(p))
            elif p.is_file():
                state[str(p)] = ("file", p.read_bytes(), st.st_mode)
            else:
                state[str(p)] = ("dir", st.st_mode)
    return state


names = st.one_of(
    st.sampled_from(EXISTING),
    st.builds(
        lambda stem, suffix: stem + suffix,
        st.text(alphabet="ab.-\n\x1b[ ", min_size=1, max_size=12).filter(
            lambda s: s not in (".", "..")
        ),
        st.sampled_from(SUFFIXES),
    ),
    st.builds(lambda n, suffix: "a" * n + suffix, st.integers(240, 262), st.sampled_from(SUFFIXES)),
)
outputs = st.builds(lambda folder, name: folder + name, st.sampled_from(FOLDERS), names)
commands = st.sampled_from(["render", "conform --json", "conform --report"])


@pytest.fixture
def no_mitsuba(monkeypatch):
    monkeypatch.setattr(conform, "_judge", lambda task: scene_result("sphere", "ok", False))


def _run(args: list[str]) -> int:
    try:
        return main(args)
    except SystemExit as exit_:  # argparse's own usage errors
        return int(exit_.code)


@settings(
    max_examples=EXAMPLES,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)
@given(command=commands, output=outputs)
@example(command="render", output="other.png")  # files of others named as the output
@example(command="conform --json", output="foreign/keep.txt")
@example(command="render", output="out_link.png")
def test_hostile_outputs_change_nothing_of_others(no_mitsuba, capsys, command, output):
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        work = _build(root)
        target = work / output
        scene = str(work / "s.toml")
        before = _snapshot(root)
        if command == "render":
            args = ["render", scene, "-o", str(target), "--spp", "1"]
        elif command == "conform --json":
            args = ["conform", scene, "--json", str(target)]
        else:
            args = ["conform", scene, "--report", str(target)]
        capsys.readouterr()
        status = _run(args)
        err = capsys.readouterr().err
        assert status in (0, 2)
        assert err.count("\n") == (status == 2), f"{args}: not one line: {err!r}"
        after = _snapshot(root)
        changed = {p for p, v in before.items() if after.get(p) != v}
        assert not changed, f"{args}: changed {sorted(changed)}"
        assert not [p for p in after if ".tracer-tmp." in p], f"{args}: temporaries left"
