"""Images are a pure function of (scene, seed): no dependence on threads or runs."""

from pathlib import Path

import numpy as np

import tracer

SCENE = Path(__file__).parents[2] / "scenes" / "tutorial-showcase.toml"


def test_one_and_two_threads_give_equal_bytes():
    scene = tracer.load_scene(SCENE)
    one = tracer.render(scene, spp=4, threads=1)
    two = tracer.render(scene, spp=4, threads=2)
    many = tracer.render(scene, spp=4, threads=7)
    for a, b in ((one, two), (one, many)):
        assert a.image.tobytes() == b.image.tobytes()
        assert a.kinds.tobytes() == b.kinds.tobytes()
        assert a.shadowed.tobytes() == b.shadowed.tobytes()
        assert a.object.tobytes() == b.object.tobytes()


def test_repeated_runs_are_equal_and_the_seed_changes_the_jitter():
    scene = tracer.load_scene(SCENE)
    a = tracer.render(scene, spp=4)
    b = tracer.render(scene, spp=4)
    c = tracer.render(scene, spp=4, seed=1)
    assert a.image.tobytes() == b.image.tobytes()
    assert not np.array_equal(a.image, c.image)
