"""The Whitted integrator computes the model (docs/scene-format.md): closed forms and invariants."""

from __future__ import annotations

import math

import colour
import mitsuba as mi
import numpy as np
import pytest
from conftest import centre, make_scene, project
from scipy.ndimage import binary_erosion

from reference.convert import load_scene_dict, scene_to_dict, shape_kinds
from reference.render import render_reference
from tracer.scene import (
    KIND_CODE,
    FiniteCylinder,
    InfiniteCylinder,
    Material,
    Mesh,
    Plane,
    PointLight,
    Sphere,
    Triangle,
)

# Relative tolerance of a centre pixel against a closed form: the pixel averages
# over its footprint, where cos / r^2 varies by ~3e-4 relative at 65 px, 40 deg.
CLOSED_FORM_RTOL = 1e-3
# Two renders of the same samples that must agree up to float32 rounding.
FLOAT_ATOL = 1e-5
# The Whitted integrator agrees with stock path on direct light only.
PATH_DELTA_E_MEAN_MAX = 0.01

ORANGE = (0.8, 0.5, 0.3)
BACKGROUND = (0.2, 0.4, 0.6)
TINT = (1.0, 0.5, 0.25)
# A triangle at z = 0 whose front (counter-clockwise) faces the camera at z = -5.
FACING = ((-3.0, -3.0, 0.0), (0.0, 3.0, 0.0), (3.0, -3.0, 0.0))
AWAY = (FACING[0], FACING[2], FACING[1])


def inverse_square(color, intensity, cos, r):
    return np.asarray(color) * intensity * cos / (math.pi * r * r)


def delta_e_mean(a: np.ndarray, b: np.ndarray) -> float:
    """CIEDE2000 mean, linear sRGB clipped to [0, 1] -> XYZ (D65) -> Lab."""
    d65 = colour.CCS_ILLUMINANTS["CIE 1931 2 Degree Standard Observer"]["D65"]

    def lab(rgb):
        xyz = colour.RGB_to_XYZ(np.clip(rgb, 0, 1), "sRGB", apply_cctf_decoding=False)
        return colour.XYZ_to_Lab(xyz, d65)

    return float(np.mean(colour.delta_E(lab(a), lab(b), method="CIE 2000")))


def sphere_scene(**kw):
    return make_scene([Sphere((0.0, 0.0, 0.0), 1.0, "m")], spp=16, **kw)


def test_sphere_centre_is_the_inverse_square_closed_form(variant):
    ref = render_reference(sphere_scene())
    # Light at the camera, 4 from the sphere's nearest point, straight on.
    expected = inverse_square(ORANGE, 10.0, 1.0, 4.0)
    np.testing.assert_allclose(centre(ref.image), expected, rtol=CLOSED_FORM_RTOL)


def test_falloff_none_drops_one_over_pi_r_squared(variant):
    ref = render_reference(sphere_scene(falloff="none"))
    np.testing.assert_allclose(centre(ref.image), np.asarray(ORANGE) * 10.0, rtol=CLOSED_FORM_RTOL)


def _no_reflection_scene(lights):
    materials = {
        "m": Material("m", ORANGE),
        "g": Material("g", (0.5, 0.5, 0.5)),
        "b": Material("b", (0.2, 0.3, 0.9), two_sided=True),
    }
    objects = [
        Sphere((0.0, 0.0, 0.0), 0.8, "m"),
        Plane((0.0, 1.0, 0.0), 1.0, "g"),
        InfiniteCylinder("y", (-2.0, 0.0, 2.0), 0.3, "b"),
        FiniteCylinder((1.6, -1.0, 0.5), (1.6, 0.2, 0.5), 0.3, True, "m"),
        Triangle(((-1.5, 0.8, -1.0), (-0.5, 1.6, -1.0), (-0.5, 0.8, -1.0)), "b"),
    ]
    return make_scene(objects, lights, materials, width=96, height=72, spp=16)


def _stock_path(scene) -> np.ndarray:
    spec = scene_to_dict(scene, scene.render.spp, integrator={"type": "path", "max_depth": 2})
    return np.array(mi.render(load_scene_dict(spec)))[..., :3]


def test_agrees_with_stock_path_without_reflection(variant):
    scene = _no_reflection_scene((PointLight((2.0, 4.0, -3.0), (1.0, 0.9, 0.8), 40.0),))
    ours = render_reference(scene).image
    path = _stock_path(scene)
    assert delta_e_mean(ours, path) <= PATH_DELTA_E_MEAN_MAX
    assert np.abs(ours - path).max() < 1e-4  # one light: path's light choice is certain


def test_two_lights_add_up(variant):
    a = PointLight((2.0, 4.0, -3.0), (1.0, 0.2, 0.2), 40.0)
    b = PointLight((-3.0, 2.0, -4.0), (0.2, 0.2, 1.0), 30.0)
    both = render_reference(_no_reflection_scene((a, b))).image
    alone = [render_reference(_no_reflection_scene((light,))).image for light in (a, b)]
    np.testing.assert_allclose(both, alone[0] + alone[1], atol=FLOAT_ATOL)
    assert both.max() > 0.1


def _shadow_scene(lights):
    objects = [Sphere((0.0, 1.0, 0.0), 0.5, "m"), Plane((0.0, 1.0, 0.0), 1.0, "m")]
    return make_scene(objects, lights, position=(0.0, 2.0, -6.0), look_at=(0.0, -1.0, 0.0))


def test_shadow_pixels_hold_only_the_other_light():
    above = PointLight((0.0, 4.0, 0.0), (1.0, 1.0, 1.0), 20.0)
    side = PointLight((3.0, 3.0, -3.0), (0.5, 1.0, 0.5), 20.0)
    both = render_reference(_shadow_scene((above, side)))
    side_only = render_reference(_shadow_scene((side,)))
    # Pixels wholly inside light 0's shadow (eroded) and out of light 1's.
    umbra = binary_erosion((both.shadowed & 1) > 0, np.ones((3, 3), bool))
    umbra &= (both.shadowed & 2) == 0
    assert umbra.sum() > 20
    assert np.all(both.kinds[umbra] == 1 << KIND_CODE["plane"])
    np.testing.assert_allclose(both.image[umbra], side_only.image[umbra], atol=FLOAT_ATOL)
    lit = (both.shadowed == 0) & (both.kinds == 1 << KIND_CODE["plane"])
    assert np.all(both.image[lit].sum(-1) > side_only.image[lit].sum(-1))
    assert (both.shadowed & 2).any()  # light 1's own shadow is masked too


def _mirror_scene(k, max_depth=4, vertices=FACING, two_sided=False):
    mats = {"m": Material("m", ORANGE, reflectivity=k, mirror_color=TINT, two_sided=two_sided)}
    return make_scene(
        [Triangle(vertices, "m")], materials=mats, background=BACKGROUND, max_depth=max_depth
    )


def test_mirror_reflects_the_background_tinted(variant):
    ref = render_reference(_mirror_scene(1.0))
    np.testing.assert_allclose(centre(ref.image), np.multiply(TINT, BACKGROUND), rtol=1e-6)
    assert centre(ref.reflected)
    assert ref.image[0, 0] == pytest.approx(BACKGROUND)  # off the mirror
    assert not ref.reflected[0, 0]


def test_mirror_at_max_depth_one_is_black_not_background(variant):
    ref = render_reference(_mirror_scene(1.0, max_depth=1))
    assert np.all(centre(ref.image) == 0.0)
    assert not ref.reflected.any()


def test_mirror_shows_a_tinted_object(variant):
    """A sphere seen in a 45-degree mirror equals, tinted, the sphere seen directly
    from the camera's mirror image."""
    mats = {
        "mirror": Material("mirror", (0.0, 0.0, 0.0), reflectivity=1.0, mirror_color=TINT),
        "m": Material("m", (0.9, 0.9, 0.9)),
    }
    # The mirror x = z faces the camera (x - z > 0 there) and turns +z into +x.
    mirror = Plane((1.0, 0.0, -1.0), 0.0, "mirror")
    ball = Sphere((5.0, 0.0, 0.0), 1.0, "m")
    # On the reflected axis, so the pixel's light gradient is even and the mirrored
    # samples (left-right flipped within the pixel) average the same.
    light = PointLight((2.0, 0.0, 0.0), (1.0, 1.0, 1.0), 20.0)
    seen = render_reference(make_scene([mirror, ball], (light,), mats, spp=16))
    image = make_scene(
        [ball], (light,), mats, position=(-5.0, 0.0, 0.0), look_at=(0.0, 0.0, 0.0), spp=16
    )
    direct = render_reference(image)
    # The light is 2 from the sphere, so cos / r^2 curves across the pixel: ~0.3%.
    expected = inverse_square((0.9, 0.9, 0.9), 20.0, 1.0, 2.0)
    np.testing.assert_allclose(centre(direct.image), expected, rtol=1e-2)
    np.testing.assert_allclose(
        centre(seen.image), np.multiply(TINT, centre(direct.image)), rtol=CLOSED_FORM_RTOL
    )
    assert centre(seen.reflected) and not centre(direct.reflected)
    assert centre(seen.kinds) == 1 << KIND_CODE["plane"]


def test_blend_is_half_diffuse_half_reflection(variant):
    half, diffuse, mirror = (render_reference(_mirror_scene(k)).image for k in (0.5, 0.0, 1.0))
    np.testing.assert_allclose(centre(half), 0.5 * centre(diffuse) + 0.5 * centre(mirror),
                               rtol=1e-5)  # fmt: skip
    # The diffuse half is the closed form: light at the camera, 5 away, straight on.
    expected = 0.5 * inverse_square(ORANGE, 10.0, 1.0, 5.0) + 0.5 * np.multiply(TINT, BACKGROUND)
    np.testing.assert_allclose(centre(half), expected, rtol=CLOSED_FORM_RTOL)


@pytest.mark.parametrize("k", [0.0, 1.0])
def test_back_face_of_one_sided_triangle_is_black(variant, k):
    ref = render_reference(_mirror_scene(k, vertices=AWAY))
    assert np.all(centre(ref.image) == 0.0)  # no light and no reflected background
    assert not centre(ref.reflected)
    assert centre(ref.kinds) == 1 << KIND_CODE["triangle"]  # still hit


def test_two_sided_back_face_is_lit_like_the_front(variant):
    back = render_reference(_mirror_scene(0.5, vertices=AWAY, two_sided=True))
    front = render_reference(_mirror_scene(0.5))
    np.testing.assert_allclose(centre(back.image), centre(front.image), rtol=1e-5)
    assert centre(back.reflected)


def _quad(x, y, z, size):
    v = np.array([[x - size, y - size, z], [x, y + size, z], [x + size, y - size, z],
                  [x, y - 2 * size, z]], dtype=float)  # fmt: skip
    return Mesh(file=__import__("pathlib").Path("quad.ply"), vertices=v,
                faces=np.array([[0, 1, 2], [0, 2, 3]], dtype=np.int32), material="m")  # fmt: skip


def test_kind_masks_name_the_first_surface(variant):
    objects = {
        "sphere": Sphere((1.5, 0.8, 0.0), 0.4, "m"),
        "cylinder-finite": FiniteCylinder((-1.5, 0.4, 0.0), (-1.5, 1.2, 0.0), 0.3, False, "m"),
        "triangle": Triangle(((1.0, -0.8, 0.0), (1.5, 0.0, 0.0), (2.0, -0.8, 0.0)), "m"),
        "mesh": _quad(-1.5, -0.4, 0.0, 0.3),
        "cylinder-infinite": InfiniteCylinder("y", (0.0, 0.0, 2.0), 0.3, "m"),
        "plane": Plane((0.0, 0.0, -1.0), 6.0, "m"),  # wall z = 6, facing the camera
    }
    where = {
        "sphere": (1.5, 0.8, 0.0),
        "cylinder-finite": (-1.5, 0.8, -0.3),
        "triangle": (1.5, -0.5, 0.0),
        "mesh": (-1.5, -0.4, 0.0),
        "cylinder-infinite": (0.0, 1.5, 1.7),
        "plane": (2.5, -2.5, 6.0),
    }
    scene = make_scene(list(objects.values()), fov=60.0)
    ref = render_reference(scene)
    for kind, point in where.items():
        row, col = project(scene, point)
        assert ref.kinds[row, col] == 1 << KIND_CODE[kind], kind
        assert np.count_nonzero(ref.kinds & (1 << KIND_CODE[kind])) > 4, kind
    assert not ref.reflected.any()


def test_black_tinted_mirror_still_counts_as_reflected(variant):
    """As in the tracer: k > 0 takes a reflected ray, whatever its tint."""
    mats = {"m": Material("m", ORANGE, reflectivity=1.0, mirror_color=(0.0, 0.0, 0.0))}
    scene = make_scene([Triangle(FACING, "m")], materials=mats, background=BACKGROUND)
    ref = render_reference(scene)
    assert centre(ref.reflected) and np.all(centre(ref.image) == 0.0)


def _ball_scene(light_x: float) -> dict:
    """A Mitsuba scene dict: unit sphere `ball`, one light at (light_x, 0, -3)."""
    to_world = mi.ScalarTransform4f().look_at([0, 0, -5], [0, 0, 0], [0, 1, 0])
    film = {"type": "hdrfilm", "width": 9, "height": 9, "rfilter": {"type": "box"},
            "pixel_format": "rgb"}  # fmt: skip
    return {
        "type": "scene",
        "sensor": {
            "type": "perspective",
            "fov": 40.0,
            "to_world": to_world,
            "film": film,
            "sampler": {"type": "independent", "sample_count": 1},
        },  # fmt: skip
        "ball": {"type": "sphere", "radius": 1.0},
        "light000": {
            "type": "point",
            "position": [light_x, 0.0, -3.0],
            "intensity": {"type": "rgb", "value": [10.0, 10.0, 10.0]},
        },  # fmt: skip
    }


class _SameIdentity:
    """One Python object standing for whichever scene it holds: a reused `id(scene)`."""

    def __init__(self, scene):
        self.scene = scene

    def shapes(self):
        return self.scene.shapes()

    def emitters(self):
        return self.scene.emitters()


def test_one_integrator_over_two_scenes_uses_each_scenes_own_tables(variant):
    """The per-scene tables are not keyed by id(scene), which Python reuses once freed."""
    from reference.integrator import register

    register()
    spec = {"type": "whitted_ref", "shape_kinds": "ball=0", "light_count": 1}
    shared = load_scene_dict(spec)
    left, right = load_scene_dict(_ball_scene(-3.0)), load_scene_dict(_ball_scene(3.0))

    # Same identity, new content (what a freed and reallocated scene looks like).
    handle = _SameIdentity(left)
    (emitter,), _, _ = shared._prepare(handle)
    assert emitter.bbox().min[0] == -3.0
    handle.scene = right
    (emitter,), _, _ = shared._prepare(handle)
    assert emitter.bbox().min[0] == 3.0

    # And in sequence through mi.render: each image is its own scene's.
    images = [np.array(mi.render(s, integrator=shared))[..., :3] for s in (left, right)]
    fresh = [np.array(mi.render(s, integrator=load_scene_dict(spec)))[..., :3]
             for s in (left, right)]  # fmt: skip
    np.testing.assert_array_equal(images[0], fresh[0])
    np.testing.assert_array_equal(images[1], fresh[1])
    assert np.abs(images[0] - images[1]).max() > 0.05  # the lights really differ


def test_meshes_sharing_a_material_keep_their_kinds(variant):
    """Two planes and a triangle of one material (as in scenes/interreflection.toml):
    each stays its own shape with its own id and kind."""
    floor = {"floor": Material("floor", (0.6, 0.6, 0.6))}
    objects = [
        Plane((0.0, 1.0, 0.0), 1.0, "floor"),  # y = -1
        Plane((0.0, 0.0, -1.0), 6.0, "floor"),  # wall z = 6
        Triangle(((-1.0, -1.0, 0.0), (0.0, 1.0, 0.0), (1.0, -1.0, 0.0)), "floor"),
    ]
    light = PointLight((0.0, 3.0, -4.0), (1.0, 1.0, 1.0), 30.0)
    scene = make_scene(objects, (light,), floor, fov=60.0)
    ref = render_reference(scene)
    for kind, point in {"plane": (2.5, -2.5, 6.0), "triangle": (0.0, 0.0, 0.0)}.items():
        row, col = project(scene, point)
        assert ref.kinds[row, col] == 1 << KIND_CODE[kind], kind
    assert ref.image.max() > 0.0
    loaded = load_scene_dict(scene_to_dict(scene, 1))
    assert sorted(s.id() for s in loaded.shapes()) == sorted(shape_kinds(scene))
