"""The reference of a Mitsuba XML scene is Mitsuba's reading of the user's own file
(issue 22), not a re-export of the import: its own filter shows, the masks still name
the model's kinds and lights, and the cache key covers the files and -D values."""

from __future__ import annotations

import dataclasses
import shutil
import warnings
from pathlib import Path

import numpy as np
import pytest

import tracer
from reference.cache import cache_key
from reference.render import render_reference

HERE = Path(__file__).parents[1] / "tracer" / "xml"
# Share of pixels whose masks the file and the model agree on: they may differ only at
# edges, where the model's disk is a polygon (within a quarter pixel of the circle)
# and a sample may land on either side (1% of mirrors.xml's pixels).
MASK_AGREEMENT_MIN = 0.98
# A 1-pixel-wide blur (Mitsuba's gaussian, stddev 0.5) moves edge pixels by far more.
FILTER_DIFFERENCE_MIN = 0.02


def _load(path: Path, **parameters: str) -> tracer.Scene:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the import's notes on filters and depth
        return tracer.load_scene(path, parameters=parameters or None)


def _as_model(scene: tracer.Scene) -> tracer.Scene:
    """The same model, as if read from a TOML file: the reference converts the model."""
    return dataclasses.replace(scene, path=scene.path.with_suffix(".toml"))


def _copy(tmp_path: Path) -> Path:
    for name in ("sphere-floor.xml", "mirrors.xml", "tetra.obj"):
        shutil.copy(HERE / name, tmp_path / name)
    shutil.copytree(HERE / "parts", tmp_path / "parts")
    return tmp_path


def test_the_files_own_filter_is_rendered(tmp_path, variant):
    text = (HERE / "sphere-floor.xml").read_text()
    path = _copy(tmp_path) / "blurred.xml"
    path.write_text(text.replace('<rfilter type="box"/>', '<rfilter type="gaussian"/>'))
    scene = _load(path, res="32", spp="4")
    from_file = render_reference(scene, spp=4)
    from_model = render_reference(_as_model(scene), spp=4)
    assert np.abs(from_file.image - from_model.image).max() > FILTER_DIFFERENCE_MIN


@pytest.mark.parametrize("name", ["sphere-floor.xml", "mirrors.xml"])
def test_the_files_masks_name_the_models_kinds_and_lights(tmp_path, variant, name):
    scene = _load(_copy(tmp_path) / name)
    from_file = render_reference(scene, spp=4)
    from_model = render_reference(_as_model(scene), spp=4)
    assert from_file.kinds.any() and from_file.shadowed.any()
    assert (from_file.kinds == from_model.kinds).mean() > MASK_AGREEMENT_MIN
    assert (from_file.shadowed == from_model.shadowed).mean() > MASK_AGREEMENT_MIN
    assert (from_file.reflected == from_model.reflected).mean() > MASK_AGREEMENT_MIN
    expected = sum({1 << tracer.scene.KIND_CODE[o.kind] for o in scene.objects})
    assert np.bitwise_or.reduce(from_file.kinds, axis=None) == expected


def test_parameters_reach_mitsuba(tmp_path, variant):
    scene = _load(_copy(tmp_path) / "sphere-floor.xml", res="24")
    assert render_reference(scene, spp=1).image.shape == (48, 24, 3)


def test_a_file_changed_after_loading_is_refused(tmp_path, variant):
    path = _copy(tmp_path) / "sphere-floor.xml"
    scene = _load(path)
    path.write_text(path.read_text().replace('value="0.6"', 'value="0.9"'))
    with pytest.raises(tracer.SceneError, match="changed since it was loaded"):
        render_reference(scene, spp=1)


def test_the_cache_key_covers_includes_and_parameters(tmp_path, variant):
    folder = _copy(tmp_path)
    key = cache_key(_load(folder / "mirrors.xml"), 4, 0, "stratified", variant)
    include = folder / "parts" / "materials.xml"
    include.write_text(include.read_text() + "<!-- the model is the same -->\n")
    edited = _load(folder / "mirrors.xml")
    assert cache_key(edited, 4, 0, "stratified", variant) != key
    a = _load(folder / "sphere-floor.xml", spp="16")
    b = _load(folder / "sphere-floor.xml")  # the same value, from the file's <default>
    assert cache_key(a, 4, 0, "stratified", variant) != cache_key(b, 4, 0, "stratified", variant)
