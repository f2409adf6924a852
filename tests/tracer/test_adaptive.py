"""Adaptive sampling (render.h): a corner-and-centre pilot, kept where it is smooth,
verified beside disagreeing neighbours, soft edges at the verify count, the full
stratified spp everywhere else."""

from functools import cache
from pathlib import Path

import numpy as np

import tracer
from tracer import DECISIONS

from .conftest import scene_from

SCENE = Path(__file__).parents[2] / "scenes" / "tutorial-showcase.toml"
SPP = 64
VERIFY = (8 // 2) ** 2  # (n / kVerifyDivisor)^2 samples check a pixel beside an edge
# render.h's kSoftEdgeContrast: a soft edge's samples differ by at most this share.
SOFT_EDGE_CONTRAST = 0.05
KEPT, VERIFIED, SOFT, REFINED = (DECISIONS.index(d) for d in DECISIONS[1:])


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
    return result.decision == REFINED


def at_pilot(result) -> np.ndarray:
    """Pixels whose value is the pilot's quadrature."""
    return np.isin(result.decision, (KEPT, VERIFIED))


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


def test_each_decision_traced_its_own_samples():
    _, adaptive, plain, _ = renders()
    e, d = extra(adaptive), adaptive.decision
    assert (plain.decision == DECISIONS.index("full")).all()
    assert set(np.unique(d)) == {KEPT, VERIFIED, SOFT, REFINED}
    assert (e[d == KEPT] == 0).all()
    assert (e[np.isin(d, (VERIFIED, SOFT))] == VERIFY).all()
    assert np.isin(e[d == REFINED], (SPP, VERIFY + SPP)).all()


def test_refined_pixels_are_the_plain_render_s():
    _, adaptive, plain, _ = renders()
    mask = refined(adaptive)
    assert mask.any()
    assert np.array_equal(adaptive.image[mask], plain.image[mask])


def test_kept_pixels_match_a_denser_render():
    # Those kept outright and those kept after verification alike.
    _, adaptive, _, dense = renders()
    kept = at_pilot(adaptive)
    assert (adaptive.decision[kept] == VERIFIED).any()
    diff = np.abs(adaptive.image[kept] - dense.image[kept]).max(axis=1)
    rel = diff / (dense.image[kept].max(axis=1) + 1e-3)
    # The quadrature is nearly exact where the pilot holds; the 256-spp render
    # itself differs from the integral by a few 1e-3 at most.
    assert np.percentile(rel, 99) < 1e-3
    assert rel.max() < 0.02


def test_soft_edges_match_a_denser_render():
    # The mean of samples that differ by under 5% of their value: off the 256-spp
    # render by a few 1e-3 as a rule, and at most by twice that bound.
    _, adaptive, _, dense = renders()
    soft = adaptive.decision == SOFT
    assert soft.any()
    diff = np.abs(adaptive.image[soft] - dense.image[soft]).max(axis=1)
    rel = diff / (dense.image[soft].max(axis=1) + 1e-3)
    assert np.percentile(rel, 99) < 0.01
    assert rel.max() < 2 * SOFT_EDGE_CONTRAST


def test_no_silhouette_is_left_at_the_pilot():
    # Neighbours whose central samples see different objects share two corners:
    # their pilots cannot both agree, so at least one of them is sampled anew.
    _, adaptive, plain, _ = renders()
    r = ~at_pilot(adaptive)
    across_x = plain.object[:, 1:] != plain.object[:, :-1]
    across_y = plain.object[1:, :] != plain.object[:-1, :]
    assert not (across_x & ~r[:, 1:] & ~r[:, :-1]).any()
    assert not (across_y & ~r[1:, :] & ~r[:-1, :]).any()


def test_one_sample_per_pixel_needs_no_pilot():
    scene, _, _, _ = renders()
    one = tracer.render(scene, spp=1, adaptive=True)
    assert one.image.tobytes() == tracer.render(scene, spp=1).image.tobytes()
    assert one.mean_spp == 1


# A perfect mirror with the shadow of a small sphere on it: the shadow is
# invisible (a mirror shows no direct light), so it must not cost samples.
MIRROR_SHADOW = """
[materials.mirror]
color = [0, 0, 0]
reflectivity = 1.0
[materials.clay]
color = [0.8, 0.5, 0.3]
[[lights]]
position = [0, 6, -1]
intensity = 50.0
[[objects]]
type = "sphere"
center = [0, 0, 0]
radius = 1.5
material = "mirror"
[[objects]]
type = "sphere"
center = [0.3, 3.2, -0.4]
radius = 0.5
material = "clay"
"""


def test_an_invisible_shadow_on_a_perfect_mirror_costs_no_samples():
    scene = scene_from(MIRROR_SHADOW, width=96, height=72, background="[0.2, 0.3, 0.4]")
    result = tracer.render(scene, spp=16, adaptive=True)
    mirror, shadowed = result.object == 0, result.shadowed != 0
    # Mirror pixels whose 3x3 neighbourhood is all mirror and holds both sides of the shadow.
    padded_shadow = np.pad(shadowed, 1, mode="edge")
    padded_mirror = np.pad(mirror, 1)
    boundary, inside = np.zeros_like(mirror), np.ones_like(mirror)
    h, w = mirror.shape
    for dy in range(3):
        for dx in range(3):
            boundary |= padded_shadow[dy : dy + h, dx : dx + w] != shadowed
            inside &= padded_mirror[dy : dy + h, dx : dx + w]
    boundary &= inside
    assert boundary.sum() >= 20  # the shadow really crosses the mirror
    # Its path signatures ignore it: none is a soft edge or refined, and most are kept
    # outright (with the invisible shadow bits in the signature, 39 of 40 took extra
    # samples: 25 verified, 14 soft edges).
    assert np.isin(result.decision[boundary], (KEPT, VERIFIED)).all()
    assert (result.decision[boundary] == KEPT).mean() > 0.75


def test_a_grey_scene_stays_grey_in_every_pixel_and_decision():
    # Each channel is computed alike, the kept pixels' quadrature included, so a grey
    # scene under a white light renders R == G == B bit for bit, whatever a pixel's
    # decision; a channel left at the pilot's centre would break it on the gradients.
    scene = scene_from(
        """
        [materials.grey]
        color = [0.5, 0.5, 0.5]
        reflectivity = 0.25
        [[lights]]
        position = [2, 5, -4]
        intensity = 30
        [[objects]]
        type = "sphere"
        center = [0, 1, 0]
        radius = 1
        material = "grey"
        [[objects]]
        type = "plane"
        normal = [0, 1, 0]
        d = 0
        material = "grey"
        """,
        width=48,
        height=36,
        background="[0.2, 0.2, 0.2]",
    )
    result = tracer.render(scene, spp=16, adaptive=True)
    assert {KEPT, REFINED} <= set(np.unique(result.decision).tolist())
    r, g, b = (result.image[..., k] for k in range(3))
    assert np.array_equal(r, g) and np.array_equal(g, b)
