"""Golden digests: every suite scene x image mode renders the approved bytes.

CI renders each scene with its long side cut to `REDUCED_SIDE` pixels; with
TRACER_GOLDEN_FULL=1 each renders at its own size against digests-full.json.
Every variant that must not change the bytes (threads, box test, dispatch,
specialisations) is rendered too and must agree with its image mode's entry.
"""

from __future__ import annotations

import dataclasses
import os

import pytest

from harness.digests.check import Scan, check_lines, long_side, update
from harness.digests.digest import compare, digest_render
from harness.digests.grid import ImageMode, Variant, image_modes, scene_key, suite_scenes
from harness.digests.library import approve_hint, default_file, load
from harness.digests.run import disagreement, render_mode, render_scene
from harness.errors import UsageError
from tracer import load_scene, render

FULL = os.environ.get("TRACER_GOLDEN_FULL") == "1"
SUITE = suite_scenes()
SMALL = next(p for p in SUITE if p.name == "sphere-one-light.toml")


@pytest.fixture(scope="module")
def library():
    path = default_file(FULL)
    if not path.exists():
        pytest.fail(f"{path} is missing: {approve_hint(FULL)}")
    return load(path)


@pytest.mark.parametrize("path", SUITE, ids=lambda p: p.name)
def test_scene_renders_its_approved_digests(path, library):
    results = render_scene(path, long_side(FULL))
    s = Scan({scene_key(path): {m: r.digest for m, r in results.items()}})
    s.disagreements = [(scene_key(path), m, d) for m, r in results.items() for d in r.disagreements]
    problems = check_lines(s, library, FULL)
    assert not problems, "\n".join(problems)


def test_the_file_covers_exactly_the_suite_and_its_modes(library):
    assert library.long_side == long_side(FULL), approve_hint(FULL)
    assert sorted(library.digests) == sorted(scene_key(p) for p in SUITE), approve_hint(FULL)
    names = [m.name for m in image_modes()]
    stale = {s: list(m) for s, m in library.digests.items() if list(m) != names}
    assert not stale, f"modes differ from the grid's for {sorted(stale)}: {approve_hint(FULL)}"


def _small_scene():
    scene = load_scene(SMALL)
    return dataclasses.replace(scene, camera=dataclasses.replace(scene.camera, width=40, height=30))


def _small_render(faults=()):
    return render_mode(_small_scene(), ImageMode("robust", False, 9), faults)


def test_a_planted_fault_fails_naming_scene_mode_array_and_pixels(library):
    key = scene_key(SMALL)
    approved = {key: {"robust/plain/9spp": _small_render().digest}}
    faulty = _small_render(faults=["lights-2pct-bright"])
    assert not faulty.disagreements
    s = Scan({key: {"robust/plain/9spp": faulty.digest}})
    lines = check_lines(s, dataclasses.replace(library, digests=approved), FULL)
    assert lines[0].startswith(f"{key} robust/plain/9spp: changed image;"), lines
    assert "of 1200 pixels" in lines[0] and "--update" in lines[-1]


def test_one_changed_pixel_is_counted_exactly():
    base = render(_small_scene(), spp=1)
    image, obj = base.image.copy(), base.object.copy()
    image[7, 11, 0] += 1.0
    obj[7, 11] = 99
    changed = dataclasses.replace(base, image=image, object=obj)
    change = compare(digest_render(base), digest_render(changed))
    assert change.arrays == ("image", "object")
    assert change.pixels() == "1 of 1200 pixels"
    assert compare(digest_render(base), digest_render(base)) is None


def test_a_variant_that_changes_the_bytes_is_reported_with_its_pixels():
    scene = _small_scene()
    ref, v = Variant(2, "avx"), Variant(1, "avx")
    a = render(scene, spp=9, threads=2)
    b = render(scene, spp=9, threads=1, faults=["half-pixel-camera"])
    d = disagreement(a, b, ref, v)
    assert d is not None and "image" in d.arrays and 0 < d.pixels <= 1200
    assert d.describe().startswith("1 thread, avx vs 2 threads, avx: image")
    assert disagreement(a, render(scene, spp=9, threads=1), ref, v) is None


def test_an_update_needs_a_reason_and_keeps_the_note(tmp_path):
    key, mode = scene_key(SMALL), "robust/plain/9spp"
    good = _small_render().digest
    bad = _small_render(faults=["lights-2pct-bright"]).digest
    path = tmp_path / "digests.json"
    update(Scan({key: {mode: good}}), path, FULL, "first", partial=False)
    with pytest.raises(UsageError, match="--reason"):
        update(Scan({key: {mode: bad}}), path, FULL, "", partial=False)
    assert load(path).digests[key][mode] == good
    changes, _ = update(Scan({key: {mode: bad}}), path, FULL, "lights 2% brighter", False)
    note = load(path).approval
    assert note["reason"] == "lights 2% brighter"
    assert note["changes"] == [f"{key} {mode}: {changes[0].change.describe()}"]
    assert "image" in changes[0].change.arrays
