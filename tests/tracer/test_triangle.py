"""Triangles: Moller-Trumbore hits, the tutorial's winding, no culling."""

import numpy as np
import pytest

import tracer

from .conftest import one_object

V = [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0]]  # normal (v2-v1) x (v3-v1) = +z


def triangle(vertices=V):
    return one_object("triangle", f"vertices = {vertices}")


def test_grid_hits_exactly_inside_the_triangle():
    xs = np.linspace(-0.5, 2.5, 61)
    x, y = np.meshgrid(xs, xs)
    o = np.stack([x.ravel(), y.ravel(), np.full(x.size, -3.0)], axis=1)
    d = np.tile([0.0, 0.0, 1.0], (len(o), 1))
    hits = tracer.intersect(triangle(), o, d)
    px, py = x.ravel(), y.ravel()
    inside = (px > 1e-9) & (py > 1e-9) & (px + py < 2 - 1e-9)
    outside = (px < -1e-9) | (py < -1e-9) | (px + py > 2 + 1e-9)
    assert (hits.prim[inside] == 0).all() and (hits.prim[outside] == -1).all()
    np.testing.assert_allclose(hits.t[inside], 3.0, rtol=1e-12)


def test_normal_follows_the_tutorial_winding():
    front = tracer.intersect(triangle(), [[0.5, 0.5, -1.0]], [[0.0, 0.0, 1.0]])
    np.testing.assert_allclose(front.normal[0], [0.0, 0.0, 1.0])
    flipped = tracer.intersect(triangle([V[0], V[2], V[1]]), [[0.5, 0.5, -1.0]], [[0.0, 0.0, 1.0]])
    np.testing.assert_allclose(flipped.normal[0], [0.0, 0.0, -1.0])


def test_back_side_is_hit_not_culled():
    hits = tracer.intersect(triangle(), [[0.5, 0.5, 1.0]], [[0.0, 0.0, -1.0]])
    assert hits.prim[0] == 0 and hits.t[0] == pytest.approx(1.0)


def test_parallel_and_behind_rays_miss():
    hits = tracer.intersect(
        triangle(), [[0.5, 0.5, 0.0], [0.5, 0.5, 1.0]], [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
    )
    assert hits.prim.tolist() == [-1, -1]
