"""Stand-ins for infinite primitives: large enough that their edge is invisible."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import make_scene

from reference import standins
from reference.convert import sensor_dict
from reference.render import render_reference
from tracer.scene import InfiniteCylinder, Material, Plane, PointLight

RED = {"red": Material("red", (0.8, 0.0, 0.0))}
BLUE_SKY = (0.0, 0.0, 1.0)


def horizon_scene(**kw):
    """A red floor y = -1 seen level (horizon through the middle row), blue sky."""
    return make_scene(
        [Plane((0.0, 2.0, 0.0), 2.0, "red")],  # normal not unit: y + 1 = 0
        lights=(PointLight((0.0, 5.0, 0.0), (1.0, 1.0, 1.0), 10.0),),
        materials=RED,
        look_at=(0.0, 0.0, 10.0),
        background=BLUE_SKY,
        falloff="none",
        **kw,
    )


def test_plane_stand_in_is_sized_by_the_pixel_angle():
    scene = horizon_scene()
    (stand,) = standins.stand_ins(scene)
    assert stand.shape == "mesh" and not stand.capped
    assert stand.gap_pixels <= standins.GAP_PIXELS_MAX + 1e-9
    # The camera is 1 above the plane: its edge must be beyond 1 / tan(pixel / 4).
    pixel = math.radians(scene.camera.fov) / scene.camera.width
    assert stand.half_size >= 1.0 / math.tan(pixel / 4)
    # Tiled about the plane's point nearest the origin, where Mitsuba's ray offset is least.
    assert stand.centre == pytest.approx((0.0, -1.0, 0.0))
    assert stand.tile_size == 1.0 and stand.tiles == 4 + 12 * stand.rings
    assert stand.tile_size * 2**stand.rings == stand.half_size


def test_cylinder_stand_in_is_level_with_the_camera():
    scene = make_scene([InfiniteCylinder("z", (1.0, 2.0, 99.0), 0.5, "m")])
    (stand,) = standins.stand_ins(scene)
    assert stand.shape == "cylinder"
    assert stand.centre == pytest.approx((1.0, 2.0, -5.0))
    assert stand.gap_pixels <= standins.GAP_PIXELS_MAX + 1e-9


def test_far_clip_is_beyond_every_stand_in():
    scene = horizon_scene()
    (stand,) = standins.stand_ins(scene)
    assert sensor_dict(scene, 1)["far_clip"] > math.sqrt(2) * stand.half_size


def _sky_below_horizon(ref) -> float:
    """Most blue (sky) seen in any row wholly below the horizon."""
    below = ref.image[ref.image.shape[0] // 2 + 1 :]
    return float(below[..., 2].max())


def test_floor_reaches_the_horizon(variant):
    ref = render_reference(horizon_scene(spp=16))
    assert _sky_below_horizon(ref) == 0.0
    assert ref.image[0, :, 2].min() == 1.0  # the top row is sky


def test_a_small_floor_shows_sky_below_the_horizon(variant, monkeypatch):
    """The check above can fail: a 100-unit floor leaves sky near the horizon."""
    monkeypatch.setattr(standins, "MAX_HALF_SIZE", 100.0)
    ref = render_reference(horizon_scene(spp=16))
    assert _sky_below_horizon(ref) > 0.0
    assert np.all(ref.image[-1, :, 2] == 0.0)
