"""The loader's errors: one test per kind of mistake, each naming file and key."""

from pathlib import Path

import pytest

import tracer
from tests.hostile import SPECIAL_KINDS, guard, special_file

GOOD = """
[scene]
title = "t"
features = ["sphere"]

[camera]
position = [0, 0, -5]
look_at = [0, 0, 0]
fov = 40
width = 32
height = 24

[materials.m]
color = [0.5, 0.5, 0.5]

[[lights]]
position = [0, 5, -5]
intensity = 10

[[objects]]
type = "sphere"
center = [0, 0, 0]
radius = 1
material = "m"
"""


def load(text: str) -> tracer.Scene:
    return tracer.parse_scene(Path("bad.toml"), text.encode())


def test_the_good_scene_loads_with_defaults():
    scene = load(GOOD)
    assert scene.camera.up == (0.0, 1.0, 0.0)
    assert scene.render.spp == 64 and scene.render.max_depth == 4
    assert scene.render.falloff == "inverse-square"
    assert scene.lights[0].color == (1.0, 1.0, 1.0)
    assert scene.materials["m"].reflectivity == 0.0


CASES = [
    # (what is wrong, old text, new text, key named, words in the message)
    ("toml syntax", "fov = 40", "fov = = 40", "", "TOML syntax error"),
    (
        "unknown section",
        "[camera]",
        "[camra]\n[camera]",
        "camra",
        "unknown key (did you mean 'camera'?)",
    ),
    (
        "unknown key",
        "radius = 1",
        "radius = 1\nradus = 2",
        "objects[0].radus",
        "did you mean 'radius'",
    ),
    ("missing key", "radius = 1\n", "", "objects[0].radius", "missing required key"),
    ("missing section", "[camera]", "[camera_]", "camera_", "unknown key"),
    ("wrong type", "radius = 1", 'radius = "one"', "objects[0].radius", "expected a number"),
    ("nan", "radius = 1", "radius = nan", "objects[0].radius", "finite"),
    (
        "infinity",
        "position = [0, 5, -5]",
        "position = [0, inf, -5]",
        "lights[0].position[1]",
        "finite",
    ),
    ("negative radius", "radius = 1", "radius = -1", "objects[0].radius", "[0,"),
    ("zero radius", "radius = 1", "radius = 0", "objects[0].radius", "positive"),
    (
        "albedo above 1",
        "color = [0.5, 0.5, 0.5]",
        "color = [0.5, 1.5, 0.5]",
        "materials.m.color[1]",
        "[0, 1]",
    ),
    ("negative intensity", "intensity = 10", "intensity = -1", "lights[0].intensity", "[0,"),
    ("zero spp", "[materials.m]", "[render]\nspp = 0\n[materials.m]", "render.spp", "[1,"),
    (
        "non-square spp",
        "[materials.m]",
        "[render]\nspp = 8\n[materials.m]",
        "render.spp",
        "perfect square",
    ),
    (
        "unknown material",
        'material = "m"',
        'material = "q"',
        "objects[0].material",
        "unknown material 'q'",
    ),
    ("unknown feature", '["sphere"]', '["spere"]', "scene.features[0]", "did you mean 'sphere'"),
    (
        "unknown type",
        'type = "sphere"',
        'type = "sphre"',
        "objects[0].type",
        "did you mean 'sphere'",
    ),
    ("bad fov", "fov = 40", "fov = 180", "camera.fov", "between 0 and 180"),
    ("up parallel to view", "fov = 40", "fov = 40\nup = [0, 0, 1]", "camera.up", "parallel"),
    (
        "image too large",
        "width = 32\nheight = 24",
        "width = 16384\nheight = 16384",
        "camera",
        "exceeds the limit",
    ),
    (
        "no lights",
        "[[lights]]\nposition = [0, 5, -5]\nintensity = 10\n",
        "",
        "lights",
        "at least one",
    ),
    (
        "gate without reason",
        "[materials.m]",
        "[gate]\nssim_min = 0.9\n[materials.m]",
        "gate.reason",
        "reason",
    ),
    (
        "flip_max above 1",
        "[materials.m]",
        "[gate]\nflip_max = 1.5\n[materials.m]",
        "gate.flip_max",
        "[0, 1]",
    ),
    ("wrong version", 'title = "t"', 'title = "t"\nversion = 2', "scene.version", "expected 1"),
]


@pytest.mark.parametrize(("what", "old", "new", "key", "words"), CASES, ids=[c[0] for c in CASES])
def test_each_mistake_names_file_and_key(what, old, new, key, words):
    assert old in GOOD
    with pytest.raises(tracer.SceneError) as info:
        load(GOOD.replace(old, new, 1))
    err = info.value
    assert err.file == "bad.toml"
    assert err.key == key
    assert words in err.message
    assert "\n" not in str(err)


def _object(body: str) -> str:
    return GOOD.replace('type = "sphere"\ncenter = [0, 0, 0]\nradius = 1\n', body)


def test_zero_plane_normal_is_refused():
    with pytest.raises(
        tracer.SceneError, match=r"objects\[0\]\.normal: expected a non-zero normal"
    ):
        load(_object('type = "plane"\nnormal = [0, 0, 0]\nd = 0\n'))


def test_degenerate_triangle_is_refused():
    body = 'type = "triangle"\nvertices = [[0, 0, 0], [1, 1, 1], [2, 2, 2]]\n'
    with pytest.raises(tracer.SceneError, match=r"objects\[0\]\.vertices: degenerate triangle"):
        load(_object(body))


def test_cylinder_needs_axis_or_end_points():
    with pytest.raises(tracer.SceneError, match=r"objects\[0\]: expected either axis"):
        load(_object('type = "cylinder"\nradius = 1\n'))
    with pytest.raises(tracer.SceneError, match=r"objects\[0\]\.axis: expected 'x', 'y' or 'z'"):
        load(_object('type = "cylinder"\naxis = "w"\ncenter = [0, 0, 0]\nradius = 1\n'))
    with pytest.raises(
        tracer.SceneError, match=r"objects\[0\]\.p1: expected a point other than p0"
    ):
        load(_object('type = "cylinder"\np0 = [0, 0, 0]\np1 = [0, 0, 0]\nradius = 1\n'))


def test_missing_file_and_directory_are_one_line_errors(tmp_path):
    with pytest.raises(tracer.SceneError, match="cannot read"):
        tracer.load_scene(tmp_path / "none.toml")
    with pytest.raises(tracer.SceneError, match="is a directory"):
        tracer.load_scene(tmp_path)


def test_not_utf8_is_refused():
    with pytest.raises(tracer.SceneError, match="not UTF-8"):
        tracer.parse_scene(Path("bad.toml"), b"\xff\xfe")


def test_every_shipped_scene_loads():
    scenes = sorted((Path(__file__).parents[2] / "scenes").glob("*.toml"))
    assert len(scenes) >= 15
    for path in scenes:
        tracer.load_scene(path)


# ---- hostile inputs (issue 20): each is refused with one line, quickly ----------------


@pytest.mark.parametrize("kind", SPECIAL_KINDS)
def test_a_special_file_as_scene_is_refused_without_reading(tmp_path, kind):
    path = special_file(kind, tmp_path / "scene.toml")
    with guard(), pytest.raises(tracer.SceneError, match="expected a regular file") as info:
        tracer.load_scene(path)
    assert "\n" not in str(info.value)


def test_a_nul_in_the_scene_path_is_one_line(tmp_path):
    with pytest.raises(tracer.SceneError, match="NUL"):
        tracer.load_scene(str(tmp_path / "a\0b.toml"))


BOMBS = [
    # (what, text added to GOOD, words of the refusal)
    ("120 KB dotted key", "x" + ".a" * 60_000 + " = 1\n", "exceed the line limit 4096"),
    ("dotted key of 9 parts", "[materials.q]\ncolor.a.b.c.d.e.f.g.h = 1\n", "9 dotted parts"),
    ("header of 5 parts", "[a.b.c.d.e]\n", "5 dotted parts exceeds the limit 4"),
    ("inline table key", "[materials.q]\ncolor = {a.b.c.d.e = 1}\n", "5 dotted parts"),
    ("500 nested arrays", "[materials.q]\nc = " + "[" * 500 + "]" * 500 + "\n", "nested deeper"),
    ("17 nested tables", "[materials.q]\nc = " + "{a=" * 17 + "1" + "}" * 17, "nested deeper"),
    ("5000-digit integer", "[materials.q]\nc = 1" + "0" * 5000 + "\n", "line limit"),
]


@pytest.mark.parametrize(("what", "extra", "words"), BOMBS, ids=[b[0] for b in BOMBS])
def test_parser_bombs_are_refused_before_parsing(what, extra, words):
    with guard(), pytest.raises(tracer.SceneError, match=words) as info:
        load(GOOD + extra)
    assert "\n" not in str(info.value)


def test_dots_inside_strings_and_numbers_are_not_key_parts():
    text = GOOD.replace('title = "t"', "title = \"a.b.c.d.e.f\"  # x.y.z.w.v\ndescription = '...'")
    assert load(text).info.title == "a.b.c.d.e.f"
    assert load(GOOD.replace("radius = 1", "radius = 1.5e-1")).objects[0].radius == 0.15


def test_the_key_count_is_bounded(monkeypatch):
    monkeypatch.setattr(tracer.limits, "MAX_TOML_KEYS", 20)
    with pytest.raises(tracer.SceneError, match="keys and table headers exceed the limit 20"):
        load(GOOD + "".join(f"[materials.m{i}]\ncolor = [0, 0, 0]\n" for i in range(10)))


def test_an_integer_past_pythons_digit_limit_is_one_line(monkeypatch):
    monkeypatch.setattr(tracer.limits, "MAX_TOML_LINE_CHARS", 10_000)
    with pytest.raises(tracer.SceneError, match="more digits than Python converts"):
        load(GOOD.replace("radius = 1", "radius = 1" + "0" * 5000))
    with pytest.raises(tracer.SceneError, match="integer of 4001 digits"):
        load(GOOD.replace("radius = 1", "radius = 1" + "0" * 4000))


@pytest.mark.parametrize("version", ["true", "1.0", '"1"'])
def test_only_the_integer_1_is_a_version(version):
    with pytest.raises(tracer.SceneError, match="scene.version: expected 1"):
        load(GOOD.replace('title = "t"', f'title = "t"\nversion = {version}'))
    assert load(GOOD.replace('title = "t"', 'title = "t"\nversion = 1')).info.title == "t"


def test_a_utf8_byte_order_mark_is_skipped():
    scene = tracer.parse_scene(Path("bom.toml"), b"\xef\xbb\xbf" + GOOD.encode())
    assert scene.info.title == "t"


@pytest.mark.parametrize("fov", ["5e-324", "1e-300", "0.0009"])
def test_a_field_of_view_below_the_minimum_is_refused(fov):
    with pytest.raises(tracer.SceneError, match=r"camera.fov: .*at least 0.001 \(the limit\)"):
        load(GOOD.replace("fov = 40", f"fov = {fov}"))
    assert load(GOOD.replace("fov = 40", "fov = 0.001")).camera.fov == 0.001


PLANE = GOOD.replace(
    'type = "sphere"\ncenter = [0, 0, 0]\nradius = 1', 'type = "plane"\nnormal = NORMAL\nd = D'
)


@pytest.mark.parametrize(
    ("normal", "d", "words"),
    [
        ("[0, 1, 0]", "1e308", "lies 1e\\+308 from the origin"),
        ("[0, 1e-3, 0]", "1e7", "lies 1e\\+10 from the origin"),
        ("[1e-300, 0, 0]", "0", "normal of length at least 1e-100"),
    ],
)
def test_a_plane_is_held_to_the_coordinate_limit(normal, d, words):
    with pytest.raises(tracer.SceneError, match=words):
        load(PLANE.replace("NORMAL", normal).replace("D", d))
    assert load(PLANE.replace("NORMAL", "[0, 2, 0]").replace("D", "2e9")).objects[0].d == 2e9


def test_control_characters_in_keys_and_names_are_quoted():
    text = GOOD.replace("[[objects]]", '[materials."a\\u001b[31m\\nb"]\ncolr = 1\n[[objects]]')
    with pytest.raises(tracer.SceneError) as info:
        load(text)
    line = str(info.value)
    assert "\\x1b[31m\\nb.colr: unknown key" in line and "\x1b" not in line and "\n" not in line
    err = tracer.SceneError("a\nb.toml", "k", "m\x1b")
    assert str(err) == "a\\nb.toml: k: m\\x1b"


def test_unclosed_strings_keep_the_bounds_check_linear_and_the_text_before_checked():
    lines = ('"\\' * 2000 + "\n") * 200  # each quote opens a string no line closes
    with guard(5), pytest.raises(tracer.SceneError, match="TOML syntax error"):
        load(GOOD + lines)
    with pytest.raises(tracer.SceneError, match="5 dotted parts"):
        load(GOOD + "[materials.q]\nb.c.d.e.f = 1\nx = 'unclosed\n")


def test_flip_max_is_read_needs_no_reason_and_is_none_when_absent():
    """It only adds a gate, so unlike the overrides it asks for no reason."""
    assert load(GOOD).gate.flip_max is None
    scene = load(GOOD.replace("[materials.m]", "[gate]\nflip_max = 0.02\n[materials.m]", 1))
    assert scene.gate.flip_max == 0.02
    assert scene.gate.reason is None
