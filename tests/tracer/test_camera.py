"""Camera orientation as Mitsuba's look_at: +x left, +y up; fov across the width."""

import math

import numpy as np

import tracer

from .conftest import scene_from

ASYMMETRIC = """
[materials.m]
color = [0.8, 0.8, 0.8]
[[lights]]
position = [0, 0, -10]
intensity = 100
[[objects]]
type = "sphere"
center = [{x}, {y}, 0]
radius = 0.4
material = "m"
"""


def lit_centroid(x, y):
    scene = scene_from(ASYMMETRIC.format(x=x, y=y), width=64, height=48)
    image = tracer.render(scene, spp=1).image.sum(axis=2)
    rows, cols = np.nonzero(image)
    return rows.mean(), cols.mean()


def test_plus_x_is_in_the_left_half():
    _, col = lit_centroid(1.0, 0.0)
    assert col < 32


def test_plus_y_is_in_the_top_half():
    row, _ = lit_centroid(0.0, 1.0)
    assert row < 24


def test_fov_spans_the_width():
    # A sphere centred at the edge of the horizontal field of view is cut in half by the border.
    fov = 40.0
    x_edge = 5.0 * math.tan(math.radians(fov / 2))
    scene = scene_from(ASYMMETRIC.format(x=x_edge, y=0), width=64, height=48, fov=fov)
    hits = tracer.render(scene, spp=1).object
    covered_cols = np.nonzero((hits == 0).any(axis=0))[0]
    assert covered_cols.min() == 0 and covered_cols.max() < 10
