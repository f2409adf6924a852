"""docs/scene-format.md names every key the loader reads and every limit's value."""

import re
from pathlib import Path

from tracer import limits, loader

DOC = (Path(__file__).parents[2] / "docs" / "scene-format.md").read_text()
# Not a scene's limit: the report's JSON inputs (docs/results-schema.md's business).
NOT_SCENE_LIMITS = {"MAX_REPORT_INPUT_BYTES"}


def _constants() -> dict[str, float]:
    return {
        name: value
        for name, value in vars(limits).items()
        if re.fullmatch(r"(MAX|MIN)_[A-Z_]+", name) and name not in NOT_SCENE_LIMITS
    }


def test_every_limit_is_quoted_with_its_value():
    quoted = {m[1]: m[2] for m in re.finditer(r"`((?:MAX|MIN)_[A-Z_]+) = ([0-9.e+-]+)`", DOC)}
    assert set(quoted) >= set(_constants())
    for name, value in _constants().items():
        assert float(quoted[name]) == value, name


def test_every_key_and_feature_word_is_documented():
    keys = [
        *loader._SCENE_KEYS,
        *loader._CAMERA_KEYS,
        *loader._RENDER_KEYS,
        *loader._MATERIAL_KEYS,
        *loader._LIGHT_KEYS,
        *loader._GATE_KEYS,
        *(k for keys in loader._OBJECT_KEYS.values() for k in keys),
    ]
    for word in [*keys, *loader.FEATURES, *loader._OBJECT_KEYS]:
        assert f"`{word}`" in DOC, word


def test_the_readme_links_it():
    readme = (Path(__file__).parents[2] / "README.md").read_text()
    assert "(docs/scene-format.md)" in readme
