"""Sphere intersection against float64 closed forms."""

import numpy as np
import pytest

import tracer
from tracer.scene import KIND_CODE

from .conftest import one_object

# The core computes in double; its hits agree with the closed form to this
# relative error (a few hundred ulps covers the projection onto the surface).
T_RTOL = 1e-12


def one_sphere(center=(0.0, 0.0, 0.0), radius=1.0):
    return one_object("sphere", f"center = {list(center)}\nradius = {radius}")


def test_grid_of_rays_hits_exactly_inside_the_disc():
    # Rays along +z from z = -10 on a grid: a hit iff x^2 + y^2 <= r^2.
    xs = np.linspace(-1.5, 1.5, 61)
    x, y = np.meshgrid(xs, xs)
    o = np.stack([x.ravel(), y.ravel(), np.full(x.size, -10.0)], axis=1)
    d = np.tile([0.0, 0.0, 1.0], (len(o), 1))
    hits = tracer.intersect(one_sphere(), o, d)
    rho2 = x.ravel() ** 2 + y.ravel() ** 2
    inside = rho2 < 1.0 - 1e-9
    outside = rho2 > 1.0 + 1e-9
    assert (hits.prim[inside] == 0).all() and (hits.kind[inside] == KIND_CODE["sphere"]).all()
    assert (hits.prim[outside] == -1).all() and np.isinf(hits.t[outside]).all()
    # t = 10 - sqrt(1 - rho^2); the normal is the hit point itself on a unit sphere.
    t_exact = 10.0 - np.sqrt(1.0 - rho2[inside])
    np.testing.assert_allclose(hits.t[inside], t_exact, rtol=T_RTOL)
    p = o[inside] + hits.t[inside, None] * d[inside]
    np.testing.assert_allclose(hits.normal[inside], p, atol=1e-12)


def test_ray_from_inside_hits_the_far_side_with_outward_normal():
    hits = tracer.intersect(one_sphere(radius=2.0), [[0.0, 0.0, 0.0]], [[1.0, 0.0, 0.0]])
    assert hits.t[0] == pytest.approx(2.0, rel=T_RTOL)
    np.testing.assert_allclose(hits.normal[0], [1.0, 0.0, 0.0], atol=1e-12)


def test_sphere_behind_the_ray_is_missed():
    hits = tracer.intersect(one_sphere(center=(0, 0, -20)), [[0.0, 0.0, -10.0]], [[0.0, 0.0, 1.0]])
    assert hits.prim[0] == -1 and np.isinf(hits.t[0])


def test_t_is_in_units_of_the_direction_length():
    hits = tracer.intersect(one_sphere(), [[0.0, 0.0, -10.0]], [[0.0, 0.0, 4.0]])
    assert hits.t[0] == pytest.approx(9.0 / 4.0, rel=T_RTOL)


def test_far_sphere_hit_and_miss_decided_right():
    # A sphere of radius 1 at distance 1e4: rays offset just inside and just outside.
    s = one_sphere(center=(0.0, 0.0, 1e4))
    o = np.array([[0.999, 0.0, 0.0], [1.001, 0.0, 0.0]])
    hits = tracer.intersect(s, o, [[0.0, 0.0, 1.0]] * 2)
    assert hits.prim.tolist() == [0, -1]
