"""The float64 oracle against closed forms of the model, and against the tracer on suite scenes."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import tracer
from harness.oracle import MAX_TRIANGLES, in_scope, render_oracle, triangle_count
from harness.threeway import NOISE_MARGIN, ThreeWay, compare_three, main, resized, sides_with

SCENES = Path(__file__).resolve().parents[2] / "scenes"
# A pixel is the mean over its area; with the narrow views below the closed form's
# variation across one pixel is below this (second order in the pixel's size).
PIXEL_RTOL = 1e-5

HEAD_ON = """
[scene]
title = "head-on"
features = ["point-light"]
[camera]
position = [0, 0, -5]
look_at = [0, 0, 0]
fov = {fov}
width = {width}
height = {height}
[render]
max_depth = {max_depth}
background = {background}
falloff = "{falloff}"
[materials.m]
color = [0.8, 0.5, 0.25]
[materials.two]
color = [0.8, 0.5, 0.25]
two_sided = true
[materials.mirror]
color = [0.4, 0.4, 0.4]
reflectivity = {k}
mirror_color = [0.5, 0.75, 1.0]
{lights}
{objects}
"""
ALBEDO = np.array([0.8, 0.5, 0.25])
LIGHT_AT_MINUS_3 = "[[lights]]\nposition = [0, 0, -3]\nintensity = 40.0\ncolor = [1, 0.5, 0.25]"
POWER = 40.0 * np.array([1.0, 0.5, 0.25])


def _scene(tmp_path: Path, objects: str, lights: str = LIGHT_AT_MINUS_3, **kw) -> tracer.Scene:
    fields = dict(
        fov=0.2, width=9, height=7, max_depth=4, background="[0, 0, 0]", falloff="inverse-square"
    )
    fields.update(k=1.0)
    fields.update(kw)
    text = HEAD_ON.format(objects=objects, lights=lights, **fields)
    path = tmp_path / "scene.toml"
    path.write_text(text)
    return tracer.load_scene(path)


def _centre(image: np.ndarray) -> np.ndarray:
    return image[image.shape[0] // 2, image.shape[1] // 2]


# Every primitive through (0, 0, -1) with its normal towards the camera at (0, 0, -5),
# lit by the light at (0, 0, -3): the centre pixel is intensity * colour * albedo / (pi 2^2).
HEAD_ON_SURFACES = {
    "sphere": 'type = "sphere"\ncenter = [0, 0, 0]\nradius = 1.0',
    "plane": 'type = "plane"\nnormal = [0, 0, -2]\nd = -2.0',
    "cylinder-infinite": 'type = "cylinder"\naxis = "y"\ncenter = [0, 7, 0]\nradius = 1.0',
    "cylinder-finite-side": 'type = "cylinder"\np0 = [-2, 0, 0]\np1 = [2, 0, 0]\nradius = 1.0',
    "cylinder-finite-cap": (
        'type = "cylinder"\np0 = [0, 0, -1]\np1 = [0, 0, 3]\nradius = 1.0\ncaps = true'
    ),
    "triangle": 'type = "triangle"\nvertices = [[-1, -1, -1], [0, 1, -1], [1, -1, -1]]',
}


@pytest.mark.parametrize("kind", sorted(HEAD_ON_SURFACES))
def test_head_on_pixel_is_the_closed_form(tmp_path, kind):
    scene = _scene(tmp_path, f"[[objects]]\n{HEAD_ON_SURFACES[kind]}\nmaterial = 'm'")
    expected = POWER * ALBEDO / (math.pi * 2.0**2)
    np.testing.assert_allclose(_centre(render_oracle(scene, spp=4)), expected, rtol=PIXEL_RTOL)


def test_mesh_head_on_pixel_is_the_closed_form(tmp_path):
    (tmp_path / "quad.obj").write_text(
        "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nf 1 3 2\nf 1 4 3\n"
    )
    scene = _scene(tmp_path, "[[objects]]\ntype = 'mesh'\nfile = 'quad.obj'\nmaterial = 'm'")
    expected = POWER * ALBEDO / (math.pi * 2.0**2)
    np.testing.assert_allclose(_centre(render_oracle(scene, spp=4)), expected, rtol=PIXEL_RTOL)


def test_open_cylinder_seen_along_its_axis_shows_the_background(tmp_path):
    tube = 'type = "cylinder"\np0 = [0, 0, -1]\np1 = [0, 0, 3]\nradius = 1.0\nmaterial = "m"'
    scene = _scene(tmp_path, f"[[objects]]\n{tube}", background="[0.1, 0.2, 0.3]")
    np.testing.assert_array_equal(_centre(render_oracle(scene, spp=4)), [0.1, 0.2, 0.3])


def _floor_scene(tmp_path, falloff: str) -> tracer.Scene:
    # Looking straight down at the floor y = 0 from y = 10; the light 2 above the origin.
    text = HEAD_ON.format(
        fov=40,
        width=201,
        height=3,
        max_depth=1,
        background="[0, 0, 0]",
        falloff=falloff,
        k=0,
        lights="[[lights]]\nposition = [0, 2, 0]\nintensity = 40.0",
        objects='[[objects]]\ntype = "plane"\nnormal = [0, 1, 0]\nd = 0\nmaterial = "m"',
    ).replace(
        "position = [0, 0, -5]\nlook_at = [0, 0, 0]",
        "position = [0, 10, 0]\nlook_at = [0, 0, 0]\nup = [0, 0, 1]",
    )
    path = tmp_path / "floor.toml"
    path.write_text(text)
    return tracer.load_scene(path)


@pytest.mark.parametrize("falloff", ["inverse-square", "none"])
def test_floor_follows_the_falloff(tmp_path, falloff):
    scene = _floor_scene(tmp_path, falloff)
    row = render_oracle(scene, spp=256)[1, :, 1] / 0.5  # green channel over its albedo
    # Column c's centre looks at x = 10 (1 - 2 (c + 1/2) / W) tan(fov / 2): the camera's
    # left is +x here (up +z, looking down -y).
    width = row.size
    x = 10 * (1 - 2 * (np.arange(width) + 0.5) / width) * math.tan(math.radians(20))
    r = np.hypot(x, 2.0)
    cos = 2.0 / r
    expected = 40.0 * cos / (math.pi * r**2) if falloff == "inverse-square" else 40.0 * cos
    # A pixel spans 0.036 units at r >= 2: over it the curve's curvature moves the mean
    # by under 5e-5, and 16 x 16 jittered strata leave a sampling error below 5e-5.
    np.testing.assert_allclose(row, expected, rtol=2e-4)


def _floor_and_ball(tmp_path, o: float, ball_y: float, eye, target, fov: float) -> tracer.Scene:
    """The floor y = o, a ball of radius 0.5 over (o, o), the light 5 above; all shifted by o."""
    eye = [o + c for c in eye]
    target = [o + c for c in target]
    text = f"""
[scene]
title = "floor and ball"
features = ["shadow"]
[camera]
position = {eye}
look_at = {target}
fov = {fov}
width = 5
height = 5
[render]
max_depth = 1
[materials.m]
color = [0.8, 0.5, 0.25]
[[lights]]
position = [{o}, {o + 5}, {o}]
intensity = 40.0
[[objects]]
type = "plane"
normal = [0, 1, 0]
d = {-o}
material = "m"
[[objects]]
type = "sphere"
center = [{o}, {o + ball_y}, {o}]
radius = 0.5
material = "m"
"""
    path = tmp_path / f"floor-{o}-{ball_y}-{fov}.toml"
    path.write_text(text)
    return tracer.load_scene(path)


# From the side and above, looking at the floor point under the light, past the ball.
ABOVE = dict(eye=[0, 3, -6], target=[0, 0, 0])


def test_shadowed_point_is_black_and_unshadowed_is_lit(tmp_path):
    shadowed = render_oracle(_floor_and_ball(tmp_path, 0.0, 2.0, fov=2, **ABOVE), spp=4)
    assert np.all(shadowed == 0.0)
    # The ball below the floor leaves the point lit: 40 * 0.5 / (pi 5^2) in green.
    lit = render_oracle(_floor_and_ball(tmp_path, 0.0, -2.0, fov=2, **ABOVE), spp=4)
    np.testing.assert_allclose(_centre(lit)[1], 40 * 0.5 / (math.pi * 25), rtol=1e-4)


@pytest.mark.parametrize("offset", [0.0, 2000.0])
def test_contact_shadow_holds_far_from_the_origin(tmp_path, offset):
    # The ball rests 1e-6 above the floor; the camera, low beside it, looks at the floor
    # point 0.05 from the contact, which the ball covers from the light 0.0025 above it.
    # 2000 units out, Mitsuba's ray offset (1 + |p|) 1500 2^-24 is 0.3 there.
    scene = _floor_and_ball(
        tmp_path, offset, 0.5 + 1e-6, eye=[0, 0.02, -1], target=[0, 0, -0.05], fov=0.05
    )
    assert np.all(render_oracle(scene, spp=4) == 0.0)
    aside = dict(eye=[0, 0.02, -1], target=[0, 0, -0.05], fov=0.05)
    lit = _floor_and_ball(tmp_path, offset, -2.0, **aside)  # the ball under the floor
    assert render_oracle(lit, spp=4).min() > 0.0


def test_images_do_not_move_with_the_origin(tmp_path):
    near = render_oracle(_floor_and_ball(tmp_path, 0.0, 0.7, fov=30, **ABOVE), 32, 24, 4, seed=3)
    far = render_oracle(_floor_and_ball(tmp_path, 2000.0, 0.7, fov=30, **ABOVE), 32, 24, 4, seed=3)
    assert (near == 0).any() and (near > 0).any()  # the view holds shadow and light
    np.testing.assert_allclose(far, near, rtol=1e-7, atol=1e-12)


# A mirror at z = 0 facing the camera; a wall z = -8 behind the camera facing +z,
# lit head-on from (0, 0, -6): the centre ray reflects straight back onto the wall.
MIRROR = """
[[objects]]
type = "plane"
normal = [0, 0, -1]
d = 0
material = "mirror"
[[objects]]
type = "plane"
normal = [0, 0, 1]
d = 8
material = "m"
"""
LIGHT_AT_MINUS_6 = "[[lights]]\nposition = [0, 0, -6]\nintensity = 40.0"


@pytest.mark.parametrize("k", [1.0, 0.5])
def test_mirror_adds_k_tint_times_the_reflected_radiance(tmp_path, k):
    scene = _scene(tmp_path, MIRROR, LIGHT_AT_MINUS_6, k=k)
    wall = 40.0 * ALBEDO / (math.pi * 2.0**2)
    mirror_diffuse = 40.0 * 0.4 / (math.pi * 6.0**2)
    expected = k * np.array([0.5, 0.75, 1.0]) * wall + (1 - k) * mirror_diffuse
    np.testing.assert_allclose(_centre(render_oracle(scene, spp=4)), expected, rtol=PIXEL_RTOL)


def test_max_depth_one_adds_nothing_for_the_reflection(tmp_path):
    scene = _scene(tmp_path, MIRROR, LIGHT_AT_MINUS_6, max_depth=1, background="[1, 1, 1]")
    np.testing.assert_array_equal(_centre(render_oracle(scene, spp=4)), [0.0, 0.0, 0.0])


def test_mirror_sees_the_background_on_a_miss(tmp_path):
    only_mirror = MIRROR.split("[[objects]]")[1]
    scene = _scene(tmp_path, "[[objects]]" + only_mirror, LIGHT_AT_MINUS_6, background="[1, 1, 1]")
    np.testing.assert_allclose(_centre(render_oracle(scene, spp=4)), [0.5, 0.75, 1.0])


INSIDE = """
[scene]
title = "inside a two-sided mirror"
features = ["reflection"]
[camera]
position = [0, 0, 0]
look_at = [0, 0, 1]
fov = 0.2
width = 3
height = 3
[render]
max_depth = 3
[materials.m]
color = [0.8, 0.5, 0.25]
reflectivity = 0.5
mirror_color = [0.5, 0.75, 1.0]
two_sided = true
[[lights]]
position = [0, 0, 0]
intensity = 40.0
[[objects]]
{surface}
material = "m"
"""
AROUND_THE_EYE = {
    "sphere": 'type = "sphere"\ncenter = [0, 0, 0]\nradius = 3.0',
    "cylinder-infinite": 'type = "cylinder"\naxis = "y"\ncenter = [0, 0, 0]\nradius = 3.0',
    "cylinder-finite": (
        'type = "cylinder"\np0 = [0, -3, 0]\np1 = [0, 3, 0]\nradius = 3.0\ncaps = true'
    ),
}


@pytest.mark.parametrize("kind", sorted(AROUND_THE_EYE))
def test_a_ray_leaving_a_curved_surface_meets_its_far_wall(tmp_path, kind):
    # Eye and light on the axis of a two-sided mirror of radius 3: the centre ray hits
    # the wall head-on, comes back through the axis to the far wall of the same surface
    # and back again: three surfaces, each lit head-on from 3 away.
    path = tmp_path / "inside.toml"
    path.write_text(INSIDE.format(surface=AROUND_THE_EYE[kind]))
    km = 0.5 * np.array([0.5, 0.75, 1.0])
    direct = 0.5 * ALBEDO * 40.0 / (math.pi * 9.0)
    expected = direct * (1 + km + km**2)
    image = render_oracle(tracer.load_scene(path), spp=4)
    np.testing.assert_allclose(_centre(image), expected, rtol=PIXEL_RTOL)


# Counter-clockwise seen from +z: its normal points away from the camera at z = -5.
BACK_TRIANGLE = 'type = "triangle"\nvertices = [[-1, -1, 0], [1, -1, 0], [0, 1, 0]]'


def test_back_face_is_black_but_two_sided_is_lit(tmp_path):
    lights = "[[lights]]\nposition = [0, 0, -4]\nintensity = 40.0"
    back = _scene(tmp_path, f"[[objects]]\n{BACK_TRIANGLE}\nmaterial = 'm'", lights,
                  background="[0.3, 0.3, 0.3]")  # fmt: skip
    np.testing.assert_array_equal(_centre(render_oracle(back, spp=4)), [0.0, 0.0, 0.0])
    two = _scene(tmp_path, f"[[objects]]\n{BACK_TRIANGLE}\nmaterial = 'two'", lights)
    expected = 40.0 * ALBEDO / (math.pi * 4.0**2)
    np.testing.assert_allclose(_centre(render_oracle(two, spp=4)), expected, rtol=PIXEL_RTOL)


def test_back_face_still_occludes(tmp_path):
    # A small triangle, its back to the camera, between the light and a wall: the
    # camera (off the axis, past the triangle) sees the wall point it shadows.
    wall = '[[objects]]\ntype = "plane"\nnormal = [0, 0, -1]\nd = 2\nmaterial = "m"'
    tri = 'type = "triangle"\nvertices = [[-0.1, -0.1, 1.5], [0.1, -0.1, 1.5], [0, 0.1, 1.5]]'
    lights = "[[lights]]\nposition = [0, 0, 1]\nintensity = 40.0"
    view = (
        "position = [0, 0, -5]\nlook_at = [0, 0, 0]",
        "position = [3, 0, -5]\nlook_at = [0, 0, 2]",
    )
    with_tri = _scene(tmp_path, f"{wall}\n[[objects]]\n{tri}\nmaterial = 'm'", lights, fov=2)
    without = _scene(tmp_path, wall, lights, fov=2)
    images = []
    for scene in (with_tri, without):
        scene.path.write_text(scene.source.decode().replace(*view))
        images.append(render_oracle(tracer.load_scene(scene.path), spp=4))
    assert np.all(_centre(images[0]) == 0.0)
    assert _centre(images[1]).min() > 0.0


def test_plus_x_lands_left_and_plus_y_on_top(tmp_path):
    lights = "[[lights]]\nposition = [0, 0, -5]\nintensity = 40.0"
    ball = '[[objects]]\ntype = "sphere"\ncenter = [{x}, {y}, 0]\nradius = 0.3\nmaterial = "m"'
    for x, y, rows, cols in ((1.5, 0.0, slice(None), slice(0, 16)), (0, 1.2, slice(0, 12), None)):
        scene = _scene(tmp_path, ball.format(x=x, y=y), lights, fov=60, width=32, height=24)
        image = render_oracle(scene, spp=4).sum(axis=2)
        lit = image > 0
        assert lit.sum() > 10
        half = np.zeros_like(lit)
        half[rows, cols if cols is not None else slice(None)] = True
        assert np.all(lit <= half), (x, y)


def test_equal_t_goes_to_the_lower_primitive_index(tmp_path):
    first = 'type = "triangle"\nvertices = [[-1, -1, -1], [0, 1, -1], [1, -1, -1]]'
    objects = f"[[objects]]\n{first}\nmaterial = 'mirror'\n[[objects]]\n{first}\nmaterial = 'm'"
    scene = _scene(tmp_path, objects, k=0.0)
    np.testing.assert_allclose(
        _centre(render_oracle(scene, spp=4)), POWER * 0.4 / (math.pi * 4), rtol=PIXEL_RTOL
    )


def test_size_and_spp_are_checked(tmp_path):
    scene = _scene(tmp_path, f"[[objects]]\n{HEAD_ON_SURFACES['sphere']}\nmaterial = 'm'")
    assert render_oracle(scene, 12, 5, spp=1).shape == (5, 12, 3)
    with pytest.raises(ValueError, match="perfect square"):
        render_oracle(scene, spp=8)


def _big_mesh_scene(tmp_path) -> tracer.Scene:
    side = 72  # a grid of 71 x 71 cells, two triangles each: 10,082
    grid = "".join(f"v {i} {j} 0\n" for i in range(side) for j in range(side))
    faces = "".join(
        f"f {a} {a + 1} {a + side}\nf {a + 1} {a + side + 1} {a + side}\n"
        for a in (i * side + j + 1 for i in range(side - 1) for j in range(side - 1))
    )
    (tmp_path / "big.obj").write_text(grid + faces)
    return _scene(tmp_path, "[[objects]]\ntype = 'mesh'\nfile = 'big.obj'\nmaterial = 'm'")


def test_scope_is_the_triangle_count(tmp_path):
    assert in_scope(tracer.load_scene(SCENES / "mesh-torus.toml"))
    big = _big_mesh_scene(tmp_path)
    assert triangle_count(big) == 2 * 71 * 71 > MAX_TRIANGLES
    assert not in_scope(big)
    with pytest.raises(ValueError, match="triangles"):
        render_oracle(big, spp=1)


# --- Against the tracer -----------------------------------------------------------------
# At 64x48 and 16 spp, two correct renderers differ by about the oracle's own two-seed
# Delta E; over the suite the tracer sat at 0.82-1.30 times it (`NOISE_MARGIN`, 1.5).
AGAINST_TRACER = ["sphere-one-light", "shadows-every-kind", "interreflection", "two-sided"]


@pytest.mark.parametrize("name", AGAINST_TRACER)
def test_tracer_agrees_with_the_oracle_within_its_noise(name):
    result = compare_three(tracer.load_scene(SCENES / f"{name}.toml"), 64, 48, 16)
    assert result.tracer_oracle <= NOISE_MARGIN * result.oracle_noise, result


def test_a_planted_fault_is_outside_the_noise():
    scene = resized(tracer.load_scene(SCENES / "sphere-one-light.toml"), 64, 48)
    from harness.metrics import delta_e_map

    oracle = render_oracle(scene, spp=16)
    noise = delta_e_map(oracle, render_oracle(scene, spp=16, seed=1)).mean()
    faulty = tracer.render(scene, spp=16, faults=["lights-2pct-bright"]).image
    assert delta_e_map(faulty, oracle).mean() > NOISE_MARGIN * noise


@pytest.mark.parametrize(
    "tm, to, mo, verdict",
    [(0.01, 0.5, 0.5, "agree"), (0.9, 0.01, 0.9, "tracer"), (0.9, 0.9, 0.01, "mitsuba"),
     (0.9, 0.5, 0.4, "neither")],
)  # fmt: skip
def test_sides_with(tm, to, mo, verdict):
    r = ThreeWay("s", 0.0, 0.02, tracer_oracle=to, mitsuba_oracle=mo, tracer_mitsuba=tm)
    assert sides_with(r) == verdict


def test_command_prints_and_counts(tmp_path, capsys):
    big = _big_mesh_scene(tmp_path).path
    args = [str(SCENES / "sphere-one-light.toml"), str(big), "--size", "16x12", "--spp", "4"]
    assert main(args) == 0
    out = capsys.readouterr().out
    assert "sphere-one-light" in out and "1 compared, 1 skipped" in out and "(10082)" in out
    assert main([str(SCENES / "sphere-one-light.toml"), "--size", "16by12"]) == 2
    assert "--size" in capsys.readouterr().err


@pytest.mark.slow
def test_the_oracle_sides_with_the_tracer_where_mitsuba_drops_an_occluder():
    # Mitsuba's shadow epsilon misses the occluder 1e-4 from the light (a known divergence,
    # the scene's description); at 2000 units out its ray offset also moves contact shadows.
    pytest.importorskip("mitsuba")
    near_light = tracer.load_scene(SCENES / "hard-occluder-near-light.toml")
    assert compare_three(near_light, 64, 48, 16, mitsuba=True).sides_with == "tracer"
    far = compare_three(tracer.load_scene(SCENES / "plane-shadow.toml"), 64, 48, 16, True, 2000.0)
    assert far.sides_with == "tracer", far
