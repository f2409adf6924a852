"""`tracer refs save`, `tracer conform --refs` without Mitsuba, `tracer refs diff`, `approve`.

Three small suite scenes, copied (a copy has the same cache key: the key holds no
path), so their references come from the cache the conformance tests fill.
"""

from __future__ import annotations

import dataclasses
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import tracer
from harness.cli import main
from harness.conform import REFERENCE_SAMPLER, reference_halves
from harness.reference_store import ReferenceStore, entry_files

REPO = Path(__file__).parents[2]
SCENES = ("sphere-one-light", "triangle-front", "two-sided")
WITHOUT_MITSUBA = Path(__file__).parent / "without_mitsuba.py"

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def suite(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("suite")
    for name in SCENES:
        shutil.copy(REPO / "scenes" / f"{name}.toml", folder)
    return folder


@pytest.fixture(scope="module")
def store(suite, tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("refs") / "store"
    assert main(["refs", "save", str(path), str(suite)]) == 0
    return path


def _without_mitsuba(*args, cwd=None) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(REPO))
    return subprocess.run(
        [sys.executable, str(WITHOUT_MITSUBA), *map(str, args)],
        capture_output=True,
        text=True,
        env=env,
        cwd=cwd,
    )


def test_store_holds_the_cached_halves_exactly(suite, store):
    from reference import cached_reference

    refs = ReferenceStore(store)
    assert sorted(refs.entries) == [f"{n}.toml" for n in SCENES]
    scene = tracer.load_scene(suite / "two-sided.toml")
    for (spp, seed), stored in zip(reference_halves(scene), refs.read(scene), strict=True):
        cached = cached_reference(scene, spp=spp, seed=seed)
        for name in ("image", "kinds", "shadowed", "reflected"):
            assert np.array_equal(getattr(stored, name), getattr(cached, name)), name
            assert getattr(stored, name).dtype == getattr(cached, name).dtype


def test_conform_gates_the_suite_from_the_store_without_mitsuba(suite, store, tmp_path):
    out = _without_mitsuba(
        "conform", "--suite", suite, "--refs", store, "--json", "r.json", cwd=tmp_path
    )
    assert out.returncode == 0, out.stdout + out.stderr
    record = json.loads((tmp_path / "r.json").read_text())
    assert len(record["scenes"]) == len(SCENES)
    assert {s["reference_store"] for s in record["scenes"]} == {str(store)}
    assert "3 passed, 0 failed" in out.stdout


def test_without_mitsuba_the_cache_path_fails(suite, tmp_path):
    """The hook works: without --refs the run needs Mitsuba and cannot start it."""
    out = _without_mitsuba("conform", suite / "two-sided.toml", cwd=tmp_path)
    assert out.returncode != 0 and "mitsuba" in out.stdout + out.stderr


def _edited(suite: Path, tmp_path: Path, old: str, new: str) -> Path:
    copy = tmp_path / "suite"
    shutil.copytree(suite, copy)
    path = copy / "two-sided.toml"
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))
    return copy


def test_a_stale_entry_is_refused_naming_what_changed(suite, store, tmp_path):
    copy = _edited(suite, tmp_path, "\n", "\n# an edit\n")
    out = _without_mitsuba("conform", "--suite", copy, "--refs", store, cwd=tmp_path)
    assert out.returncode == 2, out.stdout + out.stderr
    assert "two-sided.toml" in out.stderr and "stale" in out.stderr
    assert "scene bytes" in out.stderr and "spp" not in out.stderr
    assert "PASS" not in out.stdout  # refused before any render


def test_staleness_names_spp_seed_and_code_version(suite, store, monkeypatch):
    import reference.key

    refs = ReferenceStore(store)
    scene = tracer.load_scene(suite / "sphere-one-light.toml")
    halves = reference_halves(scene)
    assert refs.check(scene, halves, REFERENCE_SAMPLER) is None
    other = [(spp * 2, seed + 5) for spp, seed in halves]
    problem = refs.check(scene, other, REFERENCE_SAMPLER)
    assert f"spp {halves[0][0]} -> {halves[0][0] * 2}" in problem and "seed 0 -> 5" in problem
    assert "scene bytes" not in problem
    monkeypatch.setattr(reference.key, "REFERENCE_CODE_VERSION", "0123456789abcdef")
    problem = refs.check(scene, halves, REFERENCE_SAMPLER)
    assert "reference code version" in problem and "-> 0123456789ab" in problem


def test_a_scene_not_in_the_store_is_refused(store, tmp_path):
    out = _without_mitsuba("conform", REPO / "scenes" / "blend.toml", "--refs", store, cwd=tmp_path)
    assert out.returncode == 2 and "no entry" in out.stderr


def test_a_store_file_changed_since_saved_is_refused(suite, store, tmp_path):
    copy = tmp_path / "store"
    shutil.copytree(store, copy)
    exr = copy / "two-sided.toml" / "half-0.exr"
    exr.write_bytes(exr.read_bytes()[:-1] + b"\0")
    out = _without_mitsuba("conform", suite / "two-sided.toml", "--refs", copy, cwd=tmp_path)
    assert out.returncode != 0 and "half-0.exr" in out.stdout + out.stderr


def test_refs_diff_lists_per_scene_what_changed(suite, store, tmp_path, capsys):
    from harness.commands.refs import write_entries
    from harness.output_dir import claim_folder

    assert main(["refs", "diff", str(store), str(store)]) == 0
    assert capsys.readouterr().out.count("unchanged") == len(SCENES)
    # A second store: one scene's bytes edited, one image brightened, one entry gone.
    new = tmp_path / "new"
    edited = _edited(suite, tmp_path, "\n", "\n# an edit\n")
    assert main(["refs", "save", str(new), str(edited / "two-sided.toml")]) == 0
    old = ReferenceStore(store)
    scene = tracer.load_scene(suite / "sphere-one-light.toml")
    halves = old.read(scene)
    brighter = [dataclasses.replace(halves[0], image=halves[0].image * 1.5), halves[1]]
    record, files = entry_files(
        "sphere-one-light.toml", scene, reference_halves(scene), brighter, REFERENCE_SAMPLER
    )
    entries = ReferenceStore(new).entries | {"sphere-one-light.toml": record}
    write_entries(claim_folder(new, "test"), entries, files)
    capsys.readouterr()
    assert main(["refs", "diff", str(store), str(new)]) == 1
    out = capsys.readouterr().out
    assert "triangle-front.toml: removed" in out
    # Same image (the renders are deterministic), new scene bytes in both halves.
    assert "two-sided.toml: 2 changes" in out and "half 1: scene bytes" in out
    assert "sphere-one-light.toml: 1 changes" in out and "half 0: image:" in out


def test_approve_writes_references_and_digests_where_named(suite, tmp_path, capsys):
    scene = suite / "sphere-one-light.toml"
    store, digests = tmp_path / "approved", tmp_path / "digests.json"
    args = ["approve", str(scene), "--refs", str(store), "--digests", str(digests)]
    assert main(args) == 2  # new digest entries need a reason; nothing written
    assert not digests.exists() and not (store / "store.json").exists()
    assert main([*args, "--reason", "first approval"]) == 0
    out = capsys.readouterr().out
    assert "reference sphere-one-light.toml: new entry" in out and "digest " in out
    assert sorted(ReferenceStore(store).entries) == ["sphere-one-light.toml"]
    library = json.loads(digests.read_text())
    assert library["approval"]["reason"] == "first approval" and len(library["digests"]) == 1
    assert main([*args, "--reason", "again"]) == 0
    out = capsys.readouterr().out
    assert "reference sphere-one-light.toml: unchanged" in out and "no digest changed" in out


def test_approve_never_writes_into_the_package(suite, tmp_path, capsys):
    into = REPO / "harness" / "digests.json"
    args = ["approve", str(suite / "two-sided.toml"), "--refs", str(tmp_path / "s")]
    assert main([*args, "--digests", str(into), "--reason", "r"]) == 2
    assert "inside the installed package" in capsys.readouterr().err and not into.exists()


def test_quiet_silences_what_save_says_along_the_way(suite, tmp_path, capsys):
    scene = str(suite / "two-sided.toml")
    assert main(["refs", "save", str(tmp_path / "a"), scene]) == 0
    assert "tracer: saved two-sided.toml: 2 halves" in capsys.readouterr().err
    assert main(["refs", "save", "-q", str(tmp_path / "b"), scene]) == 0
    assert capsys.readouterr().err == ""


def test_verbose_conform_says_where_each_reference_came_from(suite, store, capsys):
    assert main(["conform", "-v", str(suite / "two-sided.toml"), "--refs", str(store)]) == 0
    assert "two-sided.toml: reference from --refs" in capsys.readouterr().err
