"""The shading model in closed form: Lambert, falloff, shadows, mirrors, sides."""

import math

import numpy as np
import pytest

import tracer

from .conftest import scene_from

# An odd-sized image's centre pixel is the box-filtered integral over a pixel
# around the view axis; over that small solid angle the radiance varies by
# under 1e-3 relative on these scenes.
PIXEL_RTOL = 1e-3

LIT_SPHERE = """
[materials.m]
color = [0.8, 0.4, 0.2]
[[lights]]
position = [{lx}, {ly}, -4]
intensity = 40
[[objects]]
type = "sphere"
center = [0, 0, 0]
radius = 1
material = "m"
"""


def centre_pixel(scene, spp=16):
    result = tracer.render(scene, spp=spp)
    h, w, _ = result.image.shape
    return result.image[h // 2, w // 2].astype(np.float64), result


@pytest.mark.parametrize("falloff", ["inverse-square", "none"])
def test_centre_pixel_is_the_closed_form(falloff):
    scene = scene_from(
        LIT_SPHERE.format(lx=2, ly=3), width=101, height=101, fov=10, falloff=falloff
    )
    value, _ = centre_pixel(scene)
    # The camera ray along +z hits (0, 0, -1) with normal (0, 0, -1).
    to_light = np.array([2.0, 3.0, -4.0]) - np.array([0.0, 0.0, -1.0])
    r2 = to_light @ to_light
    cos = 3.0 / math.sqrt(r2)
    scale = 40 * cos / (math.pi * r2) if falloff == "inverse-square" else 40 * cos
    np.testing.assert_allclose(value, np.array([0.8, 0.4, 0.2]) * scale, rtol=PIXEL_RTOL)


TWO_LIGHTS_AND_BLOCKER = """
[materials.m]
color = [0.6, 0.6, 0.6]
[[lights]]
position = [0, 0, -40]
color = [1, 0, 0]
intensity = 1000
[[lights]]
position = [0, 30, -1]
color = [0, 0, 1]
intensity = 500
[[objects]]
type = "plane"
normal = [0, 0, -1]
d = 0
material = "m"
[[objects]]
type = "sphere"
center = [0, 0, -20]
radius = 0.5
material = "m"
"""


def test_pixel_in_a_shadow_is_exactly_the_other_lights_sum():
    # The blocker hides the wall's centre from the red light only; the camera looks
    # from the side so that the blocker is out of view.
    scene = scene_from(TWO_LIGHTS_AND_BLOCKER, width=51, height=51, fov=2)
    scene = _with_camera(scene, position=(3, 0, -5), look_at=(0, 0, 0))
    result = tracer.render(scene, spp=1)
    hits = tracer.intersect(scene, [[3.0, 0.0, -5.0]], [[-3.0, 0.0, 5.0]])
    assert hits.prim[0] == 0  # the wall, not the blocker
    c = result.image[25, 25].astype(np.float64)
    # Red (light 0) is blocked: only the blue light from straight above the wall.
    p = np.array([0.0, 0.0, 0.0])
    to_blue = np.array([0.0, 30.0, -1.0]) - p
    cos_blue = 1.0 / np.linalg.norm(to_blue)
    blue = 0.6 * 500 * cos_blue / (math.pi * (to_blue @ to_blue))
    assert c[0] == 0.0
    assert c[2] == pytest.approx(blue, rel=PIXEL_RTOL)
    assert result.shadowed[25, 25] == 0b01


def _with_camera(scene, **changes):
    import dataclasses

    return dataclasses.replace(scene, camera=dataclasses.replace(scene.camera, **changes))


MIRROR = """
[materials.mirror]
color = [0, 0, 0]
reflectivity = 1
mirror_color = [0.5, 0.25, 1.0]
[materials.wall]
color = [1, 1, 1]
[[lights]]
position = [0, 0, -4]
intensity = 20
[[objects]]
type = "plane"
normal = [0, 0, -1]
d = 0
material = "mirror"
"""


def test_mirror_returns_tinted_background_and_depth_limit_gives_black():
    scene = scene_from(MIRROR, width=11, height=11, fov=5, background="[0.2, 0.4, 0.8]")
    value, result = centre_pixel(scene, spp=1)
    np.testing.assert_allclose(value, [0.1, 0.1, 0.8], rtol=1e-6)
    assert result.reflected.all()
    flat = scene_from(MIRROR, width=11, height=11, fov=5, max_depth=1, background="[0.2, 0.4, 0.8]")
    value, result = centre_pixel(flat, spp=1)
    np.testing.assert_array_equal(value, [0.0, 0.0, 0.0])  # not the background
    assert not result.reflected.any()


def test_blend_is_one_minus_k_diffuse_plus_k_reflection():
    body = """
    [materials.half]
    color = [0.8, 0.8, 0.8]
    reflectivity = 0.25
    [[lights]]
    position = [0, 0, -4]
    intensity = 20
    [[objects]]
    type = "plane"
    normal = [0, 0, -1]
    d = 0
    material = "half"
    """
    scene = scene_from(body, width=11, height=11, fov=2, background="[1, 1, 1]")
    value, _ = centre_pixel(scene, spp=1)
    diffuse = 0.8 * 20 / (math.pi * 16)
    np.testing.assert_allclose(value, 0.75 * diffuse + 0.25 * 1.0, rtol=PIXEL_RTOL)


BACK_FACE = """
[materials.m]
color = [0.8, 0.8, 0.8]
two_sided = {two_sided}
[[lights]]
position = [0, 0, -4]
intensity = 20
[[objects]]
type = "triangle"
vertices = [[-5, -5, 0], [5, -5, 0], [0, 5, 0]]
material = "m"
"""


def test_back_face_is_black_unless_two_sided():
    # From z = -5 this triangle's normal (+z) faces away: its back side is seen.
    one = scene_from(
        BACK_FACE.format(two_sided="false"), width=11, height=11, fov=2, background="[1, 1, 1]"
    )
    value, result = centre_pixel(one, spp=1)
    np.testing.assert_array_equal(value, 0.0)
    assert result.object[5, 5] == 0  # hit, not culled: no background
    two = scene_from(BACK_FACE.format(two_sided="true"), width=11, height=11, fov=2)
    value, _ = centre_pixel(two, spp=1)
    np.testing.assert_allclose(value, 0.8 * 20 / (math.pi * 16), rtol=PIXEL_RTOL)


def test_coloured_lights_add_per_channel():
    body = """
    [materials.m]
    color = [0.5, 0.5, 0.5]
    [[lights]]
    position = [0, 0, -4]
    color = [1, 0, 0]
    intensity = 20
    [[lights]]
    position = [0, 0, -4]
    color = [0, 0.5, 1]
    intensity = 20
    [[objects]]
    type = "plane"
    normal = [0, 0, -1]
    d = 0
    material = "m"
    """
    value, _ = centre_pixel(scene_from(body, width=11, height=11, fov=2), spp=1)
    unit = 0.5 * 20 / (math.pi * 16)
    np.testing.assert_allclose(value, [unit, 0.5 * unit, unit], rtol=PIXEL_RTOL)


def test_light_behind_the_surface_adds_nothing():
    body = LIT_SPHERE.replace("-4]", "4]")
    value, _ = centre_pixel(scene_from(body.format(lx=0, ly=0), width=11, height=11, fov=2), spp=1)
    np.testing.assert_array_equal(value, 0.0)


def test_a_light_on_the_surface_renders_finite():
    # Found by the 10,000-scene fuzz run: a light 2e-85 from a plane gave 1/r^2 = inf.
    body = """
    [materials.m]
    color = [0.0, 1.0, 0.0]
    [[lights]]
    position = [0.0, 1.0, 2e-85]
    intensity = 1.0
    [[objects]]
    type = "plane"
    normal = [0.0, 0.0, 1.0]
    d = 0.0
    material = "m"
    """
    scene = scene_from(body, width=1, height=1, fov=1)
    scene = _with_camera(
        scene, position=(0.0, 1.0, 2e-85), look_at=(0.0, 0.0, 0.0), up=(0.0, 0.0, -1.0)
    )
    image = tracer.render(scene, spp=1).image
    assert np.isfinite(image).all()
