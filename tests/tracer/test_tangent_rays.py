"""A ray that grazes a sphere or a cylinder touches it: a discriminant of exactly 0 is a hit.

The rays below pass at exactly the radius from the centre or the axis, so the
closest-approach discriminant is 0.0 in floating point (every quantity is an
exact small integer); the model's quadratic has its double root there.
"""

import numpy as np
import pytest

import tracer
from tracer.numerics import NUMERICS

from .conftest import one_object


@pytest.mark.parametrize("numerics", NUMERICS)
def test_a_ray_tangent_to_a_sphere_hits_it_at_the_touching_point(numerics):
    s = one_object("sphere", "center = [0, 0, 0]\nradius = 1.0")
    hits = tracer.intersect(s, [[1.0, 0.0, -5.0]], [[0.0, 0.0, 1.0]], numerics=numerics)
    assert hits.prim.tolist() == [0]
    assert hits.t[0] == pytest.approx(5.0, rel=1e-12)


@pytest.mark.parametrize("numerics", NUMERICS)
@pytest.mark.parametrize("axis", "xyz")
def test_a_ray_tangent_to_a_cylinder_hits_it_at_the_touching_line(axis, numerics):
    a = "xyz".index(axis)
    u, v = (a + 1) % 3, (a + 2) % 3
    origin, direction = np.zeros(3), np.zeros(3)
    origin[u], origin[v], direction[u] = -4.0, 2.0, 1.0  # passes at distance 2 from the axis
    s = one_object("cylinder", f'axis = "{axis}"\ncenter = [0, 0, 0]\nradius = 2.0')
    hits = tracer.intersect(s, [origin], [direction], numerics=numerics)
    assert hits.prim.tolist() == [0]
    assert hits.t[0] == pytest.approx(4.0, rel=1e-12)
