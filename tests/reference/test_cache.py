"""The reference cache: hits, misses, corrupt entries and the key's coverage."""

from __future__ import annotations

import dataclasses
import errno
import json
import os
import warnings

import numpy as np
import pytest
from conftest import make_scene

from reference import cache, key
from reference.cache import cache_key, cached_reference
from tracer.scene import Sphere


@pytest.fixture
def cache_dir(tmp_path, monkeypatch):
    monkeypatch.setenv(cache.CACHE_ENV, str(tmp_path))
    return tmp_path


def _scene(**kw):
    return make_scene([Sphere((0.0, 0.0, 0.0), 0.8, "m")], width=33, height=25, **kw)


def _entries(folder):
    return sorted(folder.glob("*.npz"))


def _forbid_render(monkeypatch):
    def fail(*args, **kwargs):
        raise AssertionError("rendered although cached")

    monkeypatch.setattr(cache, "render_reference", fail)


def _same(a, b):
    return all(np.array_equal(getattr(a, n), getattr(b, n)) for n in cache._ARRAYS)


def test_second_call_is_a_hit(cache_dir, monkeypatch, variant):
    first = cached_reference(_scene(), spp=4)
    assert not first.from_cache and len(_entries(cache_dir)) == 1
    _forbid_render(monkeypatch)
    second = cached_reference(_scene(), spp=4)
    assert second.from_cache and _same(first, second)
    assert second.seconds == first.seconds and second.variant == first.variant


@pytest.mark.parametrize("change", [{"spp": 9}, {"seed": 1}, {"sampler": "independent"}])
def test_changed_settings_miss(cache_dir, variant, change):
    cached_reference(_scene(), spp=4)
    other = cached_reference(_scene(), **{"spp": 4, **change})
    assert not other.from_cache and len(_entries(cache_dir)) == 2


def test_refresh_renders_again(cache_dir, variant):
    cached_reference(_scene(), spp=4)
    assert not cached_reference(_scene(), spp=4, refresh=True).from_cache


def _corrupt_truncate(path):
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])


def _corrupt_tamper(path):
    with np.load(path) as data:
        arrays = {name: data[name] for name in data.files}
    arrays["image"] = arrays["image"] * 1.01  # a valid file with the wrong numbers
    np.savez(path, **arrays)


def _corrupt_metadata(path):
    with np.load(path) as data:
        arrays = {name: data[name] for name in data.files}
    meta = json.loads(str(arrays["meta"]))
    meta["seconds"] = meta["seconds"] + 100.0  # the arrays and the stored sha256 untouched
    arrays["meta"] = np.array(json.dumps(meta))
    np.savez(path, **arrays)


@pytest.mark.parametrize("corrupt", [_corrupt_truncate, _corrupt_tamper, _corrupt_metadata])
def test_corrupt_entry_is_detected_and_rendered_again(cache_dir, variant, corrupt):
    first = cached_reference(_scene(), spp=4)
    (entry,) = _entries(cache_dir)
    corrupt(entry)
    with pytest.warns(RuntimeWarning, match="corrupt reference cache entry"):
        again = cached_reference(_scene(), spp=4)
    assert not again.from_cache and _same(first, again) and again.seconds != first.seconds + 100
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert cached_reference(_scene(), spp=4).from_cache  # repaired


def test_no_temporary_files_are_left(cache_dir, variant):
    cached_reference(_scene(), spp=4)
    assert [p.suffix for p in cache_dir.iterdir()] == [".npz"]


def test_key_covers_source_model_settings_and_code(monkeypatch):
    scene = _scene()
    base = cache_key(scene, 4, 0, "stratified", "llvm_ad_rgb")
    variants = [
        cache_key(_scene(source=b"other bytes"), 4, 0, "stratified", "llvm_ad_rgb"),
        cache_key(_scene(max_depth=2), 4, 0, "stratified", "llvm_ad_rgb"),
        cache_key(scene, 4, 0, "stratified", "scalar_rgb"),
        cache_key(scene, 4, 0, "multijitter", "llvm_ad_rgb"),
    ]
    monkeypatch.setattr(cache, "REFERENCE_CODE_VERSION", "changed")
    variants.append(cache_key(scene, 4, 0, "stratified", "llvm_ad_rgb"))
    assert base not in variants and len(set(variants)) == len(variants)


def test_key_covers_mesh_file_bytes(tmp_path):
    from tracer.scene import Mesh

    mesh_file = tmp_path / "m.ply"
    mesh_file.write_bytes(b"one")
    mesh = Mesh(mesh_file, np.eye(3), np.array([[0, 1, 2]], dtype=np.int32), "m")
    scene = dataclasses.replace(_scene(), objects=(mesh,))
    before = cache_key(scene, 4, 0, "stratified", "v")
    mesh_file.write_bytes(b"two")
    assert cache_key(scene, 4, 0, "stratified", "v") != before


def test_code_version_hashes_this_package():
    assert len(cache.REFERENCE_CODE_VERSION) == 16
    assert key.code_version() == cache.REFERENCE_CODE_VERSION


def _write_entry(args):
    folder, index = args
    import os

    os.environ[cache.CACHE_ENV] = folder
    ref = cache.ReferenceRender(
        image=np.full((8, 8, 3), 0.5, np.float32),
        kinds=np.ones((8, 8), np.uint8),
        shadowed=np.zeros((8, 8), np.uint32),
        reflected=np.zeros((8, 8), bool),
        variant="v",
        mitsuba_version="3",
        spp=1,
        passes=1,
        seconds=float(index),
        compile_seconds=None,
    )
    path = cache.cache_dir() / "same-key.npz"
    for _ in range(20):
        cache._write(path, ref)
        cache._read(path)  # raises CorruptEntry on a half-written entry
    return True


def test_parallel_writers_of_one_key_leave_a_whole_entry(tmp_path):
    import multiprocessing

    with multiprocessing.get_context("spawn").Pool(4) as pool:
        assert all(pool.map(_write_entry, [(str(tmp_path), i) for i in range(4)]))
    assert cache._read(tmp_path / "same-key.npz").kinds.sum() == 64
    assert [p.name for p in tmp_path.iterdir()] == ["same-key.npz"]


def _forbid_reference_render(monkeypatch):
    monkeypatch.setattr(cache, "render_reference", lambda *a, **k: pytest.fail("rendered first"))


def test_a_cache_folder_that_is_a_file_is_one_line_before_the_render(tmp_path, monkeypatch):
    from tracer.errors import OutputError

    not_a_folder = tmp_path / "cache"
    not_a_folder.write_text("mine")
    monkeypatch.setenv(cache.CACHE_ENV, str(not_a_folder))
    _forbid_reference_render(monkeypatch)
    with pytest.raises(OutputError, match=f"^TRACER_CACHE_DIR .*: {not_a_folder} is a file"):
        cached_reference(_scene(), spp=4, variant="scalar_rgb")
    assert not_a_folder.read_text() == "mine"


def test_an_unwritable_cache_folder_is_one_line_before_the_render(cache_dir, monkeypatch):
    from tracer import atomic
    from tracer.errors import OutputError

    def denied(*args, **kwargs):
        raise PermissionError(errno.EACCES, os.strerror(errno.EACCES))

    monkeypatch.setattr(atomic.tempfile, "mkstemp", denied)  # root would write a 0555 folder
    _forbid_reference_render(monkeypatch)
    with pytest.raises(OutputError, match="^TRACER_CACHE_DIR .*: Permission denied$"):
        cached_reference(_scene(), spp=4, variant="scalar_rgb")


def test_a_full_cache_folder_is_one_line_and_leaves_no_temporary(cache_dir, monkeypatch):
    from tracer.errors import OutputError

    def full(*args, **kwargs):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(cache.np, "savez", full)
    with pytest.raises(OutputError, match="^TRACER_CACHE_DIR .*: No space left on device$"):
        cached_reference(_scene(), spp=4)
    assert list(cache_dir.iterdir()) == []
