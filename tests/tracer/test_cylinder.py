"""Cylinders: infinite along x, y or z (the tutorial's), and finite ones."""

import numpy as np
import pytest

import tracer
from tracer.scene import KIND_CODE

from .conftest import one_object

AXES = {"x": 0, "y": 1, "z": 2}


def cylinder(fields: str):
    return one_object("cylinder", fields)


@pytest.mark.parametrize("axis", "xyz")
def test_infinite_cylinder_hits_where_the_circle_says(axis):
    a = AXES[axis]
    u, v = (a + 1) % 3, (a + 2) % 3
    center = np.array([0.3, -0.2, 0.1])
    s = cylinder(f'axis = "{axis}"\ncenter = {center.tolist()}\nradius = 0.5')
    rng = np.random.default_rng(a)
    # Rays across the axis (direction along u) from far away, offsets along v and a.
    n = 400
    o = np.zeros((n, 3))
    o[:, u] = -10.0
    o[:, v] = center[v] + rng.uniform(-0.7, 0.7, n)
    o[:, a] = rng.uniform(-100, 100, n)
    d = np.zeros((n, 3))
    d[:, u] = 1.0
    hits = tracer.intersect(s, o, d)
    off = o[:, v] - center[v]
    inside = np.abs(off) < 0.5 - 1e-9
    assert (hits.kind[inside] == KIND_CODE["cylinder-infinite"]).all()
    assert (hits.prim[np.abs(off) > 0.5 + 1e-9] == -1).all()
    t = (center[u] - o[:, u]) - np.sqrt(0.25 - off**2, where=inside, out=np.zeros(n))
    np.testing.assert_allclose(hits.t[inside], t[inside], rtol=1e-12)
    assert np.allclose(hits.normal[inside, a], 0.0)
    np.testing.assert_allclose(np.linalg.norm(hits.normal[inside], axis=1), 1.0)


@pytest.mark.parametrize("axis", "xyz")
def test_ray_parallel_to_the_axis_gives_no_nan(axis):
    d = [0.0, 0.0, 0.0]
    d[AXES[axis]] = 1.0
    s = cylinder(f'axis = "{axis}"\ncenter = [0, 0, 0]\nradius = 0.5')
    hits = tracer.intersect(s, [[0.1, 0.1, 0.1], [2.0, 2.0, 2.0]], [d, d])
    assert hits.prim.tolist() == [-1, -1]
    assert not np.isnan(hits.t).any() and not np.isnan(hits.normal).any()


def test_ray_from_inside_hits_the_wall_from_its_back():
    s = cylinder('axis = "y"\ncenter = [0, 0, 0]\nradius = 2.0')
    hits = tracer.intersect(s, [[0.0, 5.0, 0.0]], [[1.0, 0.0, 0.0]])
    assert hits.t[0] == pytest.approx(2.0)
    np.testing.assert_allclose(hits.normal[0], [1.0, 0.0, 0.0])


def test_finite_cylinder_side_is_clipped_and_caps_are_optional():
    fields = "p0 = [0, 0, 0]\np1 = [0, 2, 0]\nradius = 0.5\ncaps = {}"
    o = [[-5.0, 1.0, 0.0], [-5.0, 2.5, 0.0], [0.0, 5.0, 0.1]]
    d = [[1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, -1.0, 0.0]]
    open_hits = tracer.intersect(cylinder(fields.format("false")), o, d)
    assert open_hits.t[0] == pytest.approx(4.5)
    np.testing.assert_allclose(open_hits.normal[0], [-1.0, 0.0, 0.0])
    assert open_hits.prim[1] == -1  # above the top end
    # Down the open tube: it meets the inside wall? No: it runs parallel inside, so misses.
    assert open_hits.prim[2] == -1
    capped = tracer.intersect(cylinder(fields.format("true")), o, d)
    assert capped.t[2] == pytest.approx(3.0)
    np.testing.assert_allclose(capped.normal[2], [0.0, 1.0, 0.0])


def test_tilted_finite_cylinder_matches_closed_form():
    p0, p1 = np.array([1.0, 0.0, 0.0]), np.array([1.0, 3.0, 4.0])
    axis = (p1 - p0) / 5.0
    s = cylinder(f"p0 = {p0.tolist()}\np1 = {p1.tolist()}\nradius = 0.25")
    # A ray toward the axis' midpoint, perpendicular to the axis, from distance 3.
    mid = (p0 + p1) / 2
    across = np.cross(axis, [1.0, 0.0, 0.0])
    across /= np.linalg.norm(across)
    hits = tracer.intersect(s, [mid + 3 * across], [-across])
    assert hits.t[0] == pytest.approx(2.75, rel=1e-12)
    np.testing.assert_allclose(hits.normal[0], across, atol=1e-12)
