"""Feature masks: which pixels of a renderer's masks show each declared feature."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

import tracer
from harness.feature_masks import (
    REFLECTION_FEATURES,
    SHADOW_FEATURES,
    feature_mask,
    has_own_mask,
)
from tracer.scene import KIND_CODE

GLOBAL_FEATURES = [
    f
    for f in tracer.FEATURES
    if f not in KIND_CODE and f not in REFLECTION_FEATURES and f not in SHADOW_FEATURES
]


def bit(kind: str) -> int:
    return 1 << KIND_CODE[kind]


def masks(kinds, shadowed=None, reflected=None) -> SimpleNamespace:
    kinds = np.asarray(kinds, dtype=np.uint8)
    zeros = np.zeros(kinds.shape)
    return SimpleNamespace(
        kinds=kinds,
        shadowed=np.asarray(zeros if shadowed is None else shadowed, dtype=np.uint32),
        reflected=np.asarray(zeros if reflected is None else reflected, dtype=bool),
    )


# One row of pixels: background, a sphere, a mesh, an edge pixel whose rays first
# hit a sphere and a plane (both bits set), a plane.
ROW = masks([[0, bit("sphere"), bit("mesh"), bit("sphere") | bit("plane"), bit("plane")]])


@pytest.mark.parametrize(
    "kind, expected",
    [
        ("sphere", [0, 1, 0, 1, 0]),
        ("plane", [0, 0, 0, 1, 1]),
        ("mesh", [0, 0, 1, 0, 0]),
        ("triangle", [0, 0, 0, 0, 0]),
    ],
)
def test_a_kind_shows_wherever_its_bit_is_set_whatever_else_is(kind, expected):
    assert feature_mask(kind, ROW).tolist() == [[bool(e) for e in expected]]


def test_every_kind_reads_its_own_bit():
    for kind in KIND_CODE:
        only = masks([[bit(kind), 0xFF & ~bit(kind)]])
        assert feature_mask(kind, only).tolist() == [[True, False]], kind


def test_a_shadow_shows_where_any_light_is_shadowed_the_last_light_included():
    m = masks([[0, 0, 0]], shadowed=[[0, 1, 1 << 31]])
    for feature in SHADOW_FEATURES:
        assert feature_mask(feature, m).tolist() == [[False, True, True]]


def test_reflection_features_show_where_a_reflected_ray_was_taken():
    m = masks([[0, 0, 0]], reflected=[[0, 1, 0]])
    for feature in REFLECTION_FEATURES:
        mask = feature_mask(feature, m)
        assert mask.dtype == bool and mask.tolist() == [[False, True, False]], feature


def test_global_features_cover_every_pixel_even_where_nothing_was_hit():
    assert "camera" in GLOBAL_FEATURES and "precision" in GLOBAL_FEATURES
    empty = masks(np.zeros((2, 3)))
    for feature in GLOBAL_FEATURES:
        mask = feature_mask(feature, empty)
        assert mask.shape == (2, 3) and mask.all(), feature


def test_own_mask_is_said_of_exactly_the_features_with_a_mask_of_their_own():
    # Where nothing was hit, shadowed nor reflected, a feature's mask is empty exactly
    # when it has one of its own (conform fails it there), else it is the whole image.
    empty = masks(np.zeros((1, 2)))
    for feature in tracer.FEATURES:
        assert has_own_mask(feature) == (not feature_mask(feature, empty).any()), feature
    assert not has_own_mask("camera") and has_own_mask("interreflection")
