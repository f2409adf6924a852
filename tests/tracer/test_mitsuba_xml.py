"""Mitsuba 3 XML import: hand-written files in Mitsuba's documented format, the
mapping onto the model, and one test per refusal (each names file, line and plugin)."""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pytest

import tracer
from tests.hostile import SPECIAL_KINDS, guard, special_file
from tracer import limits
from tracer.mitsuba_plugins import EQUAL_ENERGY_RGB
from tracer.mitsuba_shapes import DISK_EDGE_PIXELS

HERE = Path(__file__).parent / "xml"

HEAD = """<?xml version="1.0"?>
<scene version="3.0.0">
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0, 0, -5" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="32"/><integer name="height" value="24"/>
      <rfilter type="box"/></film>
  </sensor>
  <emitter type="point"><point name="position" value="0, 5, -5"/></emitter>
"""
SPHERE = '  <shape type="sphere"><float name="radius" value="1"/></shape>\n'


def write(tmp_path: Path, body: str, name: str = "s.xml", head: str = HEAD) -> Path:
    path = tmp_path / name
    path.write_text(head + body + "</scene>\n")
    return path


def test_a_hand_written_scene_maps_onto_the_model():
    scene = tracer.load_scene(HERE / "sphere-floor.xml")
    cam = scene.camera
    assert (cam.position, cam.look_at, cam.up) == ((0, 2, -7), (0, 0.8, 0), (0, 1, 0))
    assert (cam.fov, cam.width, cam.height) == (40.0, 64, 48)  # $res from its <default>
    assert scene.render.spp == 16 and scene.render.max_depth == 1  # path max_depth 2
    assert [light.position for light in scene.lights] == [(3, 5, -3), (-4, 3, -2)]
    # intensity rgb, and a one-number spectrum as Mitsuba's rgb variants colour it
    assert np.multiply(scene.lights[0].color, scene.lights[0].intensity).tolist() == [40, 36, 30]
    flat = np.multiply(scene.lights[1].color, scene.lights[1].intensity)
    assert np.allclose(flat, np.multiply(12, EQUAL_ENERGY_RGB))
    sphere, *floor = scene.objects
    assert sphere.center == (0, 1, 0) and sphere.radius == 1
    assert scene.material_of(sphere).color == (0.8, 0.2, 0.2)
    assert scene.material_of(floor[0]).name == "grey"  # the <ref id>
    # the rectangle rotated to face +y and scaled by 5: two triangles whose normals point up
    for tri in floor:
        a, b, c = map(np.array, tri.vertices)
        n = np.cross(b - a, c - a)
        assert n[1] > 0 and np.allclose(n[[0, 2]], 0, atol=1e-12)
        assert np.allclose(np.abs(tri.vertices)[:, [0, 2]], 5)
    assert set(scene.info.features) == {
        "sphere",
        "triangle",
        "point-light",
        "multi-light",
        "coloured-light",
    }


def test_includes_refs_blends_disks_and_meshes():
    with warnings.catch_warnings(record=True):
        warnings.simplefilter("always")
        scene = tracer.load_scene(HERE / "mirrors.xml")
    mats = scene.materials
    assert mats["mirror"].reflectivity == 1 and mats["mirror"].mirror_color == (0.9, 0.9, 1.0)
    assert mats["glossy_green"].reflectivity == 0.25
    assert mats["glossy_green"].color == (0.1, 0.7, 0.2)
    assert mats["paper"].two_sided
    cam = scene.camera
    # fov 30 along y at 80 x 60 is wider across x: tan(fx/2) = tan(15 deg) * 80/60
    assert math.tan(math.radians(cam.fov) / 2) == pytest.approx(math.tan(math.radians(15)) * 4 / 3)
    mirror_sphere = scene.objects[0]  # scale 0.8 then translate
    assert mirror_sphere.center == (-1.5, 0.8, 0.5) and mirror_sphere.radius == pytest.approx(0.8)
    disk = [o for o in scene.objects if o.kind == "triangle"]
    assert len(disk) >= 16 and all(o.material == "paper" for o in disk)
    rim = np.array([v for o in disk for v in o.vertices])
    assert np.allclose(rim[:, 1], 0, atol=1e-12)  # rotated into the floor
    assert np.max(np.hypot(rim[:, 0], rim[:, 2])) == pytest.approx(4)
    assert "disk at line" in scene.info.description
    (mesh,) = [o for o in scene.objects if o.kind == "mesh"]
    # to_world: scale 1.2, rotate 30 deg about y, translate (0, 0.01, 2)
    assert np.allclose(mesh.vertices[0], [0, 0.01, 2])
    assert np.allclose(mesh.vertices[2], [0, 1.21, 2])
    assert np.allclose(mesh.vertices[1], [1.2 * math.cos(math.radians(30)), 0.01,
                                          2 - 1.2 * math.sin(math.radians(30))])  # fmt: skip


def test_a_disk_polygon_stays_within_a_quarter_pixel():
    from tracer.mitsuba_shapes import disk_sides

    camera = {"position": [0, 0, -3], "fov": 40.0, "width": 640, "height": 480}
    m = np.diag([2.0, 2.0, 1.0, 1.0])
    sides, error = disk_sides(m, camera)
    assert error <= DISK_EDGE_PIXELS
    # a direct measure: the sagitta of one side against the pixel size at the nearest point
    half = math.tan(math.radians(20))
    pixel = 2 * half / 640 / (1 + half**2 * (1 + 0.75**2)) * (3 - 2)
    assert 2 * (1 - math.cos(math.pi / sides)) / pixel <= DISK_EDGE_PIXELS
    assert 2 * (1 - math.cos(math.pi / (sides // 2))) / pixel > DISK_EDGE_PIXELS  # not wasteful


def test_the_toml_twin_renders_the_same_image():
    xml = tracer.load_scene(HERE / "sphere-floor.xml")
    toml = tracer.load_scene(HERE / "sphere-floor.toml")
    a = tracer.render(xml, spp=4).image
    b = tracer.render(toml, spp=4).image
    assert a.shape == b.shape and np.abs(a - b).max() < 1e-5


def test_defaults_of_mitsuba_apply(tmp_path):
    text = """<scene version="3.0.0">
      <sensor type="perspective"><float name="fov" value="45"/></sensor>
      <emitter type="point"><point name="position" value="0, 0, -1"/></emitter>
      <shape type="sphere"><point name="center" value="0, 0, 5"/></shape>
    </scene>"""
    (tmp_path / "d.xml").write_text(text)
    with pytest.warns(UserWarning, match="no rfilter"):
        scene = tracer.load_scene(tmp_path / "d.xml")
    cam = scene.camera
    assert (cam.width, cam.height) == (768, 576)  # hdrfilm's default size
    assert cam.position == (0, 0, 0) and cam.look_at == (0, 0, 1)  # identity to_world
    assert scene.materials[scene.objects[0].material].color == (0.5, 0.5, 0.5)
    assert scene.lights[0].intensity * scene.lights[0].color[0] == 1.0
    assert scene.objects[0].radius == 1.0


def test_an_edited_whitted_ref_integrator_keeps_its_falloff_and_background(tmp_path):
    integrator = """<integrator type="whitted_ref"><integer name="max_depth" value="3"/>
      <string name="falloff" value="none"/><string name="background" value="0.1,0.2,0.3"/>
      <string name="aovs" value=""/></integrator>
    """
    render = tracer.load_scene(write(tmp_path, integrator + SPHERE)).render
    assert (render.max_depth, render.falloff, render.background) == (3, "none", (0.1, 0.2, 0.3))
    odd = integrator.replace("0.1,0.2,0.3", "dark")
    with pytest.raises(tracer.SceneError, match="'background': expected 'r,g,b', got 'dark'"):
        tracer.load_scene(write(tmp_path, odd + SPHERE, "odd.xml"))
    wrong = integrator.replace('value="none"', 'value="linear"')
    with pytest.raises(tracer.SceneError, match="falloff"):
        tracer.load_scene(write(tmp_path, wrong + SPHERE, "wrong.xml"))


def test_other_filters_and_odd_sample_counts_warn(tmp_path):
    head = HEAD.replace('<rfilter type="box"/>', '<rfilter type="gaussian"/>').replace(
        "</film>", '</film><sampler type="stratified"><integer name="sample_count" value="10"/>'
        "</sampler>"
    )  # fmt: skip
    with pytest.warns(UserWarning) as caught:
        scene = tracer.load_scene(write(tmp_path, SPHERE, head=head))
    text = " ".join(str(w.message) for w in caught)
    assert "rfilter 'gaussian'" in text and "box-filters" in text
    assert "sample_count 10 rounded up to 16" in text and scene.render.spp == 16


def test_a_transform_composes_in_mitsubas_order(tmp_path):
    body = """<shape type="sphere"><transform name="to_world">
        <translate x="1"/><rotate z="1" angle="90"/><scale value="2"/>
      </transform></shape>"""
    (sphere,) = tracer.load_scene(write(tmp_path, body)).objects
    # translate (1,0,0) first, then rotate +90 about z gives (0,1,0), then scale 2
    assert np.allclose(sphere.center, (0, 2, 0)) and sphere.radius == pytest.approx(2)


REFUSED = [
    # (what, body, words in the one-line error)
    ("an unknown shape", '<shape type="cube"/>', "line 10: shape 'cube': not in the subset"),
    ("a dielectric", '<shape type="sphere"><bsdf type="dielectric"/></shape>',
     "bsdf 'dielectric': not in the subset"),
    ("an area light", '<shape type="sphere"><emitter type="area"/></shape>', "area light"),
    ("an envmap", '<emitter type="constant"/>', "emitter 'constant': not in the subset"),
    ("a Fresnel conductor",
     '<shape type="sphere"><bsdf type="conductor"><string name="material" value="Au"/>'
     "</bsdf></shape>", "Fresnel conductor"),
    ("an unknown property", '<shape type="sphere"><float name="radiuss" value="1"/></shape>',
     "property 'radiuss' is not in the subset"),
    ("a missing parameter", '<shape type="sphere"><float name="radius" value="$r"/></shape>',
     "$r has no <default>"),
    ("an elliptic sphere",
     '<shape type="sphere"><transform name="to_world"><scale x="2"/></transform></shape>',
     "shears or scales unevenly"),
    ("a sampled spectrum",
     '<emitter type="point"><spectrum name="intensity" value="400:1, 700:2"/></emitter>',
     "sampled spectrum"),
    ("a bad number", '<shape type="sphere"><float name="radius" value="1_0"/></shape>',
     "expected 1 numbers"),
    ("a ref to nothing", '<shape type="sphere"><ref id="nope"/></shape>', "no plugin has id"),
    ("the validator's own check, placed",
     '<shape type="sphere"><float name="radius" value="-1"/></shape>',
     "line 10: shape 'sphere': objects[0].radius: expected a number in [0"),
    ("an include leaving the folder", '<include filename="../x.xml"/>',
     "leaves the scene's folder"),
    ("a text node's sibling tag", "<alias id='a' as='b'/>", "not allowed directly in <scene>"),
    ("a thin lens", "", "sensor 'thinlens'"),
]  # fmt: skip


@pytest.mark.parametrize("what, body, words", REFUSED, ids=[c[0] for c in REFUSED])
def test_refused_with_file_line_and_plugin(tmp_path, what, body, words):
    head = HEAD.replace("perspective", "thinlens") if what == "a thin lens" else HEAD
    path = write(tmp_path, body + "\n" + (SPHERE if not body.startswith("<shape") else ""),
                 head=head)  # fmt: skip
    with pytest.raises(tracer.SceneError) as err:
        tracer.load_scene(path)
    message = str(err.value)
    assert message.startswith(f"{path}: ") and "\n" not in message
    assert words in message
    assert "line " in message


def test_the_command_line_refuses_in_one_line(tmp_path, capsys):
    from harness.cli import main

    path = write(tmp_path, '<shape type="cube"/>')
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"tracer: error: {path}: line 10: shape 'cube': not in the subset the model"
                   " covers (shapes: sphere, cylinder, disk, rectangle, ply, obj); see"
                   " docs/mitsuba-xml.md"]  # fmt: skip


def test_mirrored_and_scaled_cameras_are_refused(tmp_path):
    for op, words in (('<scale x="-1"/>', "mirrors the image"), ('<scale value="2"/>', "scales")):
        head = HEAD.replace(
            '<lookat origin="0, 0, -5" target="0, 0, 0" up="0, 1, 0"/>',
            f'<translate z="-5"/>{op}',
        )
        with pytest.raises(tracer.SceneError, match=words):
            tracer.load_scene(write(tmp_path, SPHERE, head=head))


# ---- hostile XML ---------------------------------------------------------------

BOMB = """<?xml version="1.0"?>
<!DOCTYPE scene [<!ENTITY a "aaaaaaaaaa"><!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">
<!ENTITY c "&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;"><!ENTITY d "&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;">]>
<scene version="3.0.0"><string name="x" value="&d;"/></scene>"""
EXTERNAL = """<?xml version="1.0"?>
<!DOCTYPE scene [<!ENTITY secret SYSTEM "file:///etc/passwd">]>
<scene version="3.0.0">&secret;</scene>"""


@pytest.mark.parametrize("text", [BOMB, EXTERNAL], ids=["billion-laughs", "external-entity"])
def test_no_entity_is_ever_expanded(tmp_path, text):
    (tmp_path / "e.xml").write_text(text)
    with guard(), pytest.raises(tracer.SceneError, match="DOCTYPE"):
        tracer.load_scene(tmp_path / "e.xml")


def test_nesting_elements_and_includes_are_bounded(tmp_path, monkeypatch):
    deep = "<shape type='sphere'>" * (limits.MAX_XML_DEPTH + 1)
    with guard(), pytest.raises(tracer.SceneError, match="nested deeper than the limit"):
        tracer.load_scene(write(tmp_path, deep))
    # a file that includes itself stops at the include depth
    with guard(), pytest.raises(tracer.SceneError, match="includes nested deeper"):
        tracer.load_scene(write(tmp_path, '<include filename="s.xml"/>'))
    monkeypatch.setattr(limits, "MAX_XML_ELEMENTS", 50)
    with pytest.raises(tracer.SceneError, match="more than 50 elements"):
        tracer.load_scene(write(tmp_path, SPHERE * 60))


def test_an_oversized_scene_is_refused_before_it_is_parsed(tmp_path, monkeypatch):
    monkeypatch.setattr(limits, "MAX_SCENE_BYTES", 2000)
    path = write(tmp_path, "<!--" + "x" * 3000 + "-->" + SPHERE)
    with pytest.raises(tracer.SceneError, match="exceed the limit 2000"):
        tracer.load_scene(path)


@pytest.mark.parametrize("kind", SPECIAL_KINDS)
def test_special_files_are_refused(tmp_path, kind):
    path = special_file(kind, tmp_path / "scene.xml")
    with guard(), pytest.raises(tracer.SceneError, match="expected a regular file"):
        tracer.load_scene(path)


def test_an_include_must_be_a_regular_file(tmp_path):
    special_file("fifo", tmp_path / "part.xml")
    with guard(), pytest.raises(tracer.SceneError, match="part.xml.*: is a FIFO"):
        tracer.load_scene(write(tmp_path, '<include filename="part.xml"/>' + SPHERE))


# ---- load_dict -------------------------------------------------------------------


def test_load_dict_takes_the_toml_tree():
    import tomllib

    scenes = Path(__file__).parents[2] / "scenes"
    tree = tomllib.loads((scenes / "sphere-one-light.toml").read_text())
    from_dict = tracer.load_dict(tree, path=scenes / "x.toml")
    from_file = tracer.load_scene(scenes / "sphere-one-light.toml")
    assert from_dict.camera == from_file.camera and from_dict.objects == from_file.objects
    assert from_dict.materials == from_file.materials and from_dict.lights == from_file.lights
    tree["camera"]["fov"] = 200
    with pytest.raises(tracer.SceneError, match="camera.fov"):
        tracer.load_dict(tree)


def test_load_dict_takes_mitsubas_dict_form():
    spec = {
        "type": "scene",
        "sensor": {
            "type": "perspective",
            "fov": 45.0,
            "to_world": np.array(
                [[-1.0, 0, 0, 0], [0, 1, 0, 1], [0, 0, -1, 5], [0, 0, 0, 1]]
            ),  # at (0, 1, 5) looking down -z
            "film": {"type": "hdrfilm", "width": 40, "height": 30, "rfilter": {"type": "box"}},
            "sampler": {"type": "independent", "sample_count": 9},
        },
        "white": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.9, 0.9, 0.9]}},
        "key": {"type": "point", "position": [0, 4, 2], "intensity": {"type": "rgb",
                "value": 20.0}},
        "ball": {"type": "sphere", "radius": 0.5, "bsdf": {"type": "ref", "id": "white"}},
    }  # fmt: skip
    scene = tracer.load_dict(spec)
    cam = scene.camera
    assert cam.position == (0, 1, 5) and cam.look_at == (0, 1, 4) and cam.up == (0, 1, 0)
    assert scene.render.spp == 9 and scene.materials["white"].color == (0.9, 0.9, 0.9)
    assert scene.lights[0].color == (20, 20, 20)
    spec["ball"]["type"] = "cube"
    with pytest.raises(tracer.SceneError, match=r"<dict>: ball: shape 'cube'"):
        tracer.load_dict(spec)


def test_parameters_win_over_defaults_as_mitsubas_d():
    first = HERE / "docs-style-first.xml"
    scene = tracer.load_scene(first, parameters={"res": "20", "spp": "9"})
    assert (scene.camera.width, scene.camera.height, scene.render.spp) == (20, 20, 9)
    assert scene.parameters == (("res", "20"), ("spp", "9"))
    plain = tracer.load_scene(first)
    assert (plain.camera.width, plain.render.spp, plain.parameters) == (48, 16, ())
    assert plain.source != scene.source  # the parameters are in the cache's record


def test_a_parameter_no_name_uses_is_refused_as_mitsuba_does():
    with pytest.raises(tracer.SceneError, match=r"not used in the file: \$speed") as err:
        tracer.load_scene(HERE / "docs-style-first.xml", parameters={"speed": "2"})
    assert "docs-style-first.xml" in str(err.value)


def test_a_toml_scene_refuses_parameters():
    with pytest.raises(tracer.SceneError, match="apply only to Mitsuba XML scenes"):
        tracer.load_scene(HERE / "sphere-floor.toml", parameters={"res": "8"})


def test_docs_style_files_map_onto_the_model():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        refs = tracer.load_scene(HERE / "docs-style-refs.xml")
    kinds = sorted(o.kind for o in refs.objects)
    assert kinds == ["sphere", "triangle", "triangle"]
    mats = {refs.material_of(o).reflectivity for o in refs.objects}
    assert mats == {0.0, 1.0}
    assert any(refs.material_of(o).two_sided for o in refs.objects)
    first = tracer.load_scene(HERE / "docs-style-first.xml")
    assert sorted(o.kind for o in first.objects) == ["mesh", "sphere"]
