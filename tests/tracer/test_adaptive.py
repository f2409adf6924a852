"""Adaptive sampling (render.h): a corner-and-centre pilot, kept where it is smooth,
verified beside disagreeing neighbours, the full stratified spp everywhere else."""

from functools import cache
from pathlib import Path

import numpy as np

import tracer

SCENE = Path(__file__).parents[2] / "scenes" / "tutorial-showcase.toml"
SPP = 64
VERIFY = (8 // 2) ** 2  # (n / kVerifyDivisor)^2 samples check a pixel beside an edge


@cache
def renders():
    scene = tracer.load_scene(SCENE)
    return (
        scene,
        tracer.render(scene, spp=SPP, adaptive=True),
        tracer.render(scene, spp=SPP),
        tracer.render(scene, spp=256),
    )


def pilot_samples(h: int, w: int) -> np.ndarray:
    # Every pixel traces its centre and owns its top-left corner; the last column
    # and row own the corners beyond them too.
    owned = np.ones((h, w), np.int32)
    owned[:, -1] += 1
    owned[-1, :] += 1
    owned[-1, -1] += 1
    return 1 + owned


def extra(result) -> np.ndarray:
    """Samples a pixel traced beyond the pilot: 0, VERIFY, SPP or VERIFY + SPP."""
    return result.samples - pilot_samples(*result.samples.shape)


def refined(result) -> np.ndarray:
    return extra(result) >= SPP


def test_is_bit_identical_across_thread_counts():
    scene, adaptive, _, _ = renders()
    for threads in (1, 7):
        other = tracer.render(scene, spp=SPP, adaptive=True, threads=threads)
        for name in ("image", "samples", "object", "kinds", "shadowed", "reflected"):
            assert getattr(other, name).tobytes() == getattr(adaptive, name).tobytes(), name
        assert other.rays == adaptive.rays


def test_counts_every_pilot_sample_once_and_saves_samples():
    scene, adaptive, _, _ = renders()
    w, h = scene.camera.width, scene.camera.height
    pilot = w * h + (w + 1) * (h + 1)  # every centre and every corner
    assert int(pilot_samples(h, w).sum()) == pilot
    assert set(np.unique(extra(adaptive))) == {0, VERIFY, SPP, VERIFY + SPP}
    assert 2 < adaptive.mean_spp < SPP / 4


def test_refined_pixels_are_the_plain_render_s():
    _, adaptive, plain, _ = renders()
    mask = refined(adaptive)
    assert mask.any()
    assert np.array_equal(adaptive.image[mask], plain.image[mask])


def test_kept_pixels_match_a_denser_render():
    # Those kept outright and those kept after verification alike.
    _, adaptive, _, dense = renders()
    kept = ~refined(adaptive)
    assert (extra(adaptive)[kept] == VERIFY).any()
    diff = np.abs(adaptive.image[kept] - dense.image[kept]).max(axis=1)
    rel = diff / (dense.image[kept].max(axis=1) + 1e-3)
    # The quadrature is nearly exact where the pilot holds; the 256-spp render
    # itself differs from the integral by a few 1e-3 at most.
    assert np.percentile(rel, 99) < 1e-3
    assert rel.max() < 0.02


def test_no_silhouette_is_left_at_the_pilot():
    # Neighbours whose central samples see different objects share two corners:
    # their pilots cannot both agree, so at least one of them is refined.
    _, adaptive, plain, _ = renders()
    r = refined(adaptive)
    across_x = plain.object[:, 1:] != plain.object[:, :-1]
    across_y = plain.object[1:, :] != plain.object[:-1, :]
    assert not (across_x & ~r[:, 1:] & ~r[:, :-1]).any()
    assert not (across_y & ~r[1:, :] & ~r[:-1, :]).any()


def test_one_sample_per_pixel_needs_no_pilot():
    scene, _, _, _ = renders()
    one = tracer.render(scene, spp=1, adaptive=True)
    assert one.image.tobytes() == tracer.render(scene, spp=1).image.tobytes()
    assert one.mean_spp == 1
