"""The scene generator: valid, reproducible scenes that declare what their masks show."""

from __future__ import annotations

import collections
import json
import time
from pathlib import Path

import numpy as np
import pytest

import tracer
from harness.feature_masks import feature_mask, has_own_mask
from harness.scenegen import PROFILES, generate, generate_scene
from harness.scenegen.__main__ import main
from harness.scenegen.draw import draw_scene
from harness.scenegen.features import MIN_MASK_PIXELS, scene_size
from harness.scenegen.scene import (
    MIN_AREA_OF_SIZE_SQUARED,
    MIN_CONTENT_FRACTION,
    MIN_LIT_FRACTION,
    MIN_RADIUS_OF_SIZE,
    _rng,
)

SEED = 2026
COUNT = 40
# The generator judges coverage on its pixel-centre rays at 1 spp; a render at
# another spp and jitter seed sees a pixel or two of an edge differently.
COVERAGE_MARGIN = 0.05
# Words a fixed population of 40 must show at least this often; `precision`
# (5% of draws) may show once.
MIN_WORD_COUNT = 3
RARE_WORDS = {"precision": 1}


@pytest.fixture(scope="module")
def population(tmp_path_factory) -> tuple[Path, dict]:
    out = tmp_path_factory.mktemp("population")
    start = time.perf_counter()
    generate(SEED, COUNT, "small", out)
    seconds = time.perf_counter() - start
    assert seconds < 10 * COUNT * 0.2, f"{seconds:.1f} s for {COUNT} small scenes"
    return out, json.loads((out / "scenes.json").read_text())


def test_every_scene_loads_and_declares_its_manifest_features(population):
    out, manifest = population
    assert (manifest["seed"], manifest["profile"], manifest["count"]) == (SEED, "small", COUNT)
    assert len(manifest["scenes"]) == COUNT
    for record in manifest["scenes"]:
        scene = tracer.load_scene(out / record["file"])
        assert list(scene.info.features) == record["features"]
        assert [scene.camera.width, scene.camera.height] == record["size"]
        assert record["triangles"] == sum(len(o.faces) for o in scene.objects if o.kind == "mesh")
        assert record["lights"] == len(scene.lights)


def test_declared_masks_are_large_and_scenes_lit_and_framed(population):
    out, manifest = population
    small = PROFILES["small"]
    for record in manifest["scenes"]:
        scene = tracer.load_scene(out / record["file"])
        cam = scene.camera
        assert cam.width <= small.width[1] and cam.height <= small.height[1]
        assert 16 <= scene.render.spp <= 64 and scene.mesh_files == tuple(
            out / m for m in record["meshes"]
        )
        result = tracer.render(scene, spp=4, seed=1)
        for word in scene.info.features:
            if has_own_mask(word):
                pixels = int(feature_mask(word, result).sum())
                assert pixels >= MIN_MASK_PIXELS, (record["file"], word, pixels)
        content = float((result.object >= 0).mean())
        lit = float((result.image.max(axis=2) > 1e-3).mean())
        assert content >= MIN_CONTENT_FRACTION - COVERAGE_MARGIN, (record["file"], content)
        assert lit >= MIN_LIT_FRACTION - COVERAGE_MARGIN, (record["file"], lit)


def test_mask_words_are_exactly_those_of_the_probe_render(population):
    # A small scene is probed at its own size at 1 spp, jitter seed 0: the
    # declared mask words are exactly those whose mask there has >= 50 pixels.
    out, manifest = population
    for record in manifest["scenes"]:
        scene = tracer.load_scene(out / record["file"])
        result = tracer.render(scene, spp=1)
        shown = {
            w
            for w in ("sphere", "plane", "cylinder-infinite", "cylinder-finite", "triangle")
            + ("mesh", "shadow", "reflection")
            if feature_mask(w, result).sum() >= MIN_MASK_PIXELS
        }
        declared = set(record["features"]) & {
            "sphere", "plane", "cylinder-infinite", "cylinder-finite", "triangle", "mesh",
            "shadow", "reflection",
        }  # fmt: skip
        assert declared == shown, record["file"]


def test_no_scene_is_degenerate(population):
    out, manifest = population
    for record in manifest["scenes"]:
        scene = tracer.load_scene(out / record["file"])
        size = scene_size(scene)
        for obj in scene.objects:
            if hasattr(obj, "radius"):
                assert obj.radius >= MIN_RADIUS_OF_SIZE * size
            if obj.kind in ("triangle", "mesh"):
                v = np.asarray(obj.vertices)
                f = obj.faces if obj.kind == "mesh" else np.array([[0, 1, 2]])
                area = 0.5 * np.linalg.norm(
                    np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]]), axis=1
                )
                assert area.min() > MIN_AREA_OF_SIZE_SQUARED * size**2


def test_every_feature_word_appears_across_the_population(population, capsys):
    _, manifest = population
    counts = collections.Counter(w for r in manifest["scenes"] for w in r["features"])
    with capsys.disabled():
        print(f"\nfeatures over {COUNT} small scenes of seed {SEED}:")
        print("  " + ", ".join(f"{w} {counts[w]}" for w in tracer.FEATURES))
    for word in tracer.FEATURES:
        assert counts[word] >= RARE_WORDS.get(word, MIN_WORD_COUNT), (word, counts[word])


def test_same_seed_gives_the_same_bytes_and_a_scene_alone_is_the_same(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    generate(77, 5, "small", a)
    generate(77, 5, "small", b)
    names = sorted(p.name for p in a.iterdir())
    assert names == sorted(p.name for p in b.iterdir()) and len(names) > 5
    for name in names:
        assert (a / name).read_bytes() == (b / name).read_bytes(), name
    alone = generate_scene(77, 4, "small")
    assert alone.toml.encode() == (a / "scene-0004.toml").read_bytes()
    assert generate_scene(78, 4, "small").toml != alone.toml


def test_drawn_seed_is_printed_first_and_reproduces_the_run(tmp_path, capsys):
    assert main(["--count", "2", "--out", str(tmp_path / "drawn"), "--quiet"]) == 0
    first = capsys.readouterr().out.splitlines()[0]
    seed = int(first.split()[1])
    assert first.startswith("seed ")
    assert json.loads((tmp_path / "drawn" / "scenes.json").read_text())["seed"] == seed
    assert main(["--seed", str(seed), "--count", "2", "--out", str(tmp_path / "again")]) == 0
    for name in ("scene-0000.toml", "scene-0001.toml", "scenes.json"):
        assert (tmp_path / "drawn" / name).read_bytes() == (tmp_path / "again" / name).read_bytes()


def test_refuses_a_folder_it_did_not_write(tmp_path, capsys):
    (tmp_path / "notes.txt").write_text("mine")
    assert main(["--seed", "1", "--count", "1", "--out", str(tmp_path)]) == 2
    captured = capsys.readouterr()
    assert len(captured.err.strip().splitlines()) == 1 and "--out" in captured.err
    assert captured.out == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"]


def test_rewrites_its_own_folder_and_drops_stale_scenes(tmp_path):
    generate(5, 3, "small", tmp_path)
    generate(5, 2, "small", tmp_path)
    left = {p.name for p in tmp_path.glob("scene-*.toml")}
    assert left == {"scene-0000.toml", "scene-0001.toml"}


def test_bench_draws_stay_in_the_profile():
    bench = PROFILES["bench"]
    for index in range(3):
        spec = draw_scene(_rng(9, index, bench, 0), bench, f"scene-{index:04d}")
        cam, render = spec.camera, spec.render
        assert bench.width[0] <= cam["width"] <= bench.width[1]
        assert bench.height[0] <= cam["height"] <= bench.height[1]
        assert 1 <= len(spec.lights) <= bench.lights[1]
        assert len(spec.objects) - len(spec.meshes) <= bench.objects[1]
        assert sum(len(f) for _, f in spec.meshes.values()) <= bench.max_triangles
        side = int(render["spp"] ** 0.5)
        assert side * side == render["spp"] and 16 <= render["spp"] <= 1024
        assert 1 <= render["max_depth"] <= bench.max_depth


def test_index_writes_that_scene_alone(tmp_path, capsys):
    assert main(["--seed", "77", "--index", "3", "--out", str(tmp_path), "--quiet"]) == 0
    manifest = json.loads((tmp_path / "scenes.json").read_text())
    assert [r["index"] for r in manifest["scenes"]] == [3]
    toml = (tmp_path / "scene-0003.toml").read_text()
    assert toml == generate_scene(77, 3, "small").toml
    assert sorted(p.name for p in tmp_path.glob("*.toml")) == ["scene-0003.toml"]


@pytest.mark.parametrize("edit", ["edited-scene", "their-file-named-like-a-scene"])
def test_never_rewrites_a_scene_file_it_did_not_write(tmp_path, capsys, edit):
    assert main(["--seed", "5", "--count", "1", "--out", str(tmp_path), "--quiet"]) == 0
    theirs = tmp_path / ("scene-0000.toml" if edit == "edited-scene" else "scene-0001.toml")
    theirs.write_text("# mine\n")
    capsys.readouterr()
    assert main(["--seed", "5", "--count", "2", "--out", str(tmp_path), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"holds {theirs.name} (" in err, err
    assert theirs.read_text() == "# mine\n"
