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


def test_adaptive_is_bit_identical_across_threads_and_saves_samples():
    scene = tracer.load_scene(SCENE)
    one = tracer.render(scene, spp=64, threads=1, adaptive=True)
    two = tracer.render(scene, spp=64, threads=2, adaptive=True)
    assert one.image.tobytes() == two.image.tobytes()
    assert one.samples.tobytes() == two.samples.tobytes()
    assert 4 <= one.mean_spp < 64
    assert set(np.unique(one.samples)) <= {4, 4 + 64}


def test_adaptive_keeps_the_pilot_only_inside_smooth_regions():
    scene = tracer.load_scene(SCENE)
    plain = tracer.render(scene, spp=64)
    adaptive = tracer.render(scene, spp=64, adaptive=True)
    kept = adaptive.samples == 4
    # Where the pilot is kept, the pixel is smooth: 4 samples agree with 64 closely.
    diff = np.abs(adaptive.image[kept] - plain.image[kept]).max(axis=1)
    scale = plain.image[kept].max(axis=1) + 1e-3
    assert np.percentile(diff / scale, 99) < 0.02
    # Every silhouette pixel (the object seen changes next to it) was refined.
    edge = np.zeros_like(kept)
    edge[:, 1:] |= plain.object[:, 1:] != plain.object[:, :-1]
    edge[1:, :] |= plain.object[1:, :] != plain.object[:-1, :]
    assert not (edge & kept).any()
