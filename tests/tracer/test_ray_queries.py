"""RayQueries: one core scene for many batches, with the answers of the one-call functions."""

import numpy as np

import tracer

from .conftest import scene_from

BODY = """
[materials.m]
color = [0.5, 0.5, 0.5]
reflectivity = 0.5
[[lights]]
position = [0, 5, -5]
intensity = 10
[[objects]]
type = "sphere"
center = [0, 0, 0]
radius = 1.0
material = "m"
[[objects]]
type = "plane"
normal = [0, 1, 0]
d = 1.0
material = "m"
"""


def test_ray_queries_answer_as_the_functions_do_batch_after_batch():
    scene = scene_from(BODY)
    rays = tracer.RayQueries(scene)
    rng = np.random.default_rng(5)
    for _ in range(3):
        o = rng.uniform(-3, 3, (200, 3)) + [0, 0, -6]
        d = rng.normal(size=(200, 3))
        a, b = rays.intersect(o, d), tracer.intersect(scene, o, d)
        for name in ("t", "prim", "kind", "normal"):
            np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
        lights = np.tile([0.0, 5.0, -5.0], (200, 1))
        np.testing.assert_array_equal(
            rays.shadow_query(o, d, lights), tracer.shadow_query(scene, o, d, lights)
        )
        np.testing.assert_array_equal(
            rays.bounce_query(o, d, 4), tracer.bounce_query(scene, o, d, 4)
        )
    assert (rays.intersect(o, d).prim >= 0).any()  # the batches hit something


def test_ray_queries_take_a_numerics_mode():
    scene = scene_from(BODY)
    o, d = np.array([[0.0, 0.0, -5.0]]), np.array([[0.0, 0.0, 1.0]])
    for mode in tracer.NUMERICS:
        hits = tracer.RayQueries(scene, numerics=mode).intersect(o, d)
        assert hits.prim.tolist() == [0] and abs(hits.t[0] - 4.0) < 1e-6
