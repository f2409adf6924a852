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


def test_far_clip_is_beyond_every_stand_in(variant):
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


# The plane 0.5x + 2y - z + 1.5 = 0 (scenes/plane-abcd.toml), lit from its front.
TILTED = Plane((0.5, 2.0, -1.0), 1.5, "m")
TILTED_LIGHT = PointLight((0.0, 2.0, -4.0), (1.0, 1.0, 1.0), 30.0)


def tilted_scene(**kw):
    """As the scene file, 200 x 150: its pixels make the stand-in 4096 across."""
    return make_scene([TILTED], (TILTED_LIGHT,), position=(0.0, 0.0, -6.0), fov=60.0,
                      width=200, height=150, **kw)  # fmt: skip


def _frame(plane):
    n = np.asarray(plane.normal, dtype=float) / np.linalg.norm(plane.normal)
    helper = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    t1 = np.cross(helper, n)
    t1 /= np.linalg.norm(t1)
    return n, t1, np.cross(n, t1)


@pytest.mark.parametrize(
    "plane", [TILTED, Plane((0.0, 1.0, 0.0), 0.0, "m"), Plane((1.0, 1.0, 1.0), -300.0, "m")]
)
def test_plane_mesh_is_watertight_and_faces_the_normal(plane):
    scene = make_scene([plane], (TILTED_LIGHT,))
    (stand,) = standins.stand_ins(scene)
    vertices, faces = standins.plane_mesh(stand, plane)
    assert len(standins.plane_tiles(stand)) == stand.tiles
    # Every edge is shared by exactly two faces, except on the outer boundary.
    edges: dict[tuple[int, int], int] = {}
    for face in faces.tolist():
        for a, b in zip(face, face[1:] + face[:1], strict=True):
            edges[min(a, b), max(a, b)] = edges.get((min(a, b), max(a, b)), 0) + 1
    n, t1, t2 = _frame(plane)
    rel = vertices.astype(float) - np.asarray(stand.centre)
    uv = np.stack([rel @ t1, rel @ t2], axis=1)
    side = np.where(np.isclose(np.abs(uv), stand.half_size, rtol=1e-6), np.sign(uv), 0.0)
    for (a, b), count in edges.items():
        on_rim = np.any((side[a] != 0) & (side[a] == side[b]))  # both on one outer side
        assert count == (1 if on_rim else 2), (uv[a], uv[b])
    # Counter-clockwise about the normal, and covering the whole square once.
    v = vertices.astype(float)[faces]
    cross = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    assert np.all(cross @ n > 0)
    area = 0.5 * np.linalg.norm(cross, axis=1).sum()
    assert area == pytest.approx((2 * stand.half_size) ** 2, rel=1e-5)


@pytest.mark.parametrize("plane", [TILTED, Plane((1.0, 1.0, 1.0), -300.0, "m")])
def test_plane_tiles_keep_mitsubas_hit_error_inside_its_ray_offset(plane):
    """Mitsuba's hit point is off the surface by a few |vertex| * 2^-24, its ray offset
    is (1 + max|p|) * 1500 * 2^-24: every tile keeps |vertex| / (1 + |p|) under 7."""
    scene = make_scene([plane], (TILTED_LIGHT,))
    (stand,) = standins.stand_ins(scene)
    _, t1, t2 = _frame(plane)
    centre = np.asarray(stand.centre)
    worst = 0.0
    for u0, v0, u1, v1 in standins.plane_tiles(stand):
        corners = [centre + u * t1 + v * t2 for u in (u0, u1) for v in (v0, v1)]
        vmax = max(np.abs(c).max() for c in corners)
        # Nearest point of the tile to the origin: the centre is the origin's foot.
        du, dv = (max(lo, min(0.0, hi)) for lo, hi in ((u0, u1), (v0, v1)))
        pmin = math.sqrt(centre @ centre + du * du + dv * dv) / math.sqrt(3.0)
        worst = max(worst, vmax / (1.0 + pmin))
    assert worst < 7.0


def test_a_tilted_plane_has_no_false_self_shadow(variant):
    ref = render_reference(tilted_scene(spp=4))
    assert (ref.kinds > 0).mean() > 0.3
    assert not ref.shadowed.any()


def test_one_rectangle_shows_the_self_shadow(variant, monkeypatch):
    """The check above can fail: the former stand-in, one 4096-unit quad centred
    below the camera (Mitsuba's `rectangle`: two triangles), puts hit points below
    the plane near the origin."""
    from reference import convert

    def one_quad(stand, plane):
        n, t1, t2 = _frame(plane)
        camera = np.asarray(tilted_scene().camera.position)
        foot = camera - (camera @ n + plane.d / np.linalg.norm(plane.normal)) * n
        h = stand.half_size
        corners = [foot + u * t1 + v * t2
                   for u, v in ((-h, -h), (h, -h), (h, h), (-h, h))]  # fmt: skip
        return np.array(corners, np.float32), np.array([[0, 1, 2], [0, 2, 3]], np.uint32)

    monkeypatch.setattr(convert, "plane_mesh", one_quad)
    ref = render_reference(tilted_scene(spp=16))
    # 55 pixels here; 14% of the image without Embree's robust mode (the old stand-in).
    assert np.count_nonzero(ref.shadowed) > 20


def test_rays_aimed_at_the_seams_all_hit(variant):
    """Rays at points along every tile edge and diagonal (short of the vertices) hit.

    At a vertex itself Embree, even in robust mode, lets about 1 in 1000 rays aimed
    within 1e-7 of it through (as in any Mitsuba mesh; a regular grid does the same):
    a region of about 1e-9 of a pixel, which no test here asks about.
    """
    import mitsuba as mi

    from reference.convert import load_scene_dict, scene_to_dict

    scene = tilted_scene()
    (stand,) = standins.stand_ins(scene)
    _, t1, t2 = _frame(TILTED)
    fractions = np.linspace(0.0, 1.0, 65)[1:-1]
    uv = []
    for u0, v0, u1, v1 in standins.plane_tiles(stand):
        if max(abs(u0), abs(u1), abs(v0), abs(v1)) <= 64.0:
            for f in fractions:
                uv += [(u0 + f * (u1 - u0), v0), (u0, v0 + f * (v1 - v0)),
                       (u0 + f * (u1 - u0), v0 + f * (v1 - v0)),
                       (u0 + f * (u1 - u0), v1 - f * (v1 - v0))]  # fmt: skip
    uv = np.array(uv)
    targets = np.asarray(stand.centre) + uv[:, :1] * t1 + uv[:, 1:] * t2
    mi_scene = load_scene_dict(scene_to_dict(scene, 1, integrator={"type": "path"}))
    for origin in [(0.0, 0.0, -6.0), (0.3, 5.0, -2.0), (10.0, 20.0, 3.0)]:
        d = targets - np.asarray(origin)
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        o = mi.Point3f(*(mi.Float(np.full(len(d), c, dtype=np.float32)) for c in origin))
        ray = mi.Ray3f(o, mi.Vector3f(*(mi.Float(d[:, i].astype(np.float32)) for i in range(3))))
        assert np.all(np.array(mi_scene.ray_test(ray))), origin


def test_a_long_cylinder_has_no_false_self_shadow(variant):
    """Mitsuba's cylinder takes its hit point from the ray: its length adds no error."""
    cyl = InfiniteCylinder("x", (0.0, 0.3, 1.0), 0.7, "m")
    light = PointLight((1.0, 3.0, -3.0), (1.0, 1.0, 1.0), 30.0)
    scene = make_scene([cyl], (light,), spp=4)
    (stand,) = standins.stand_ins(scene)
    assert stand.half_size >= 2048 and stand.tiles == 1
    ref = render_reference(scene)
    assert (ref.kinds > 0).mean() > 0.2
    assert not ref.shadowed.any()
