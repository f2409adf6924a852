"""XML import's one-line refusals name what a user wrote: a second BSDF, a texture where
a number goes, an include that cannot be read, an id used twice; `-D` values may be numbers."""

from __future__ import annotations

import pytest

import tracer

from .test_mitsuba_xml import HEAD, HERE, SPHERE, write


def test_a_shape_with_two_bsdfs_is_refused_as_mitsuba_refuses_it(tmp_path):
    body = SPHERE.replace("</shape>", '<bsdf type="diffuse"/><bsdf type="diffuse"/></shape>')
    with pytest.raises(
        tracer.SceneError, match="shape 'sphere': a shape takes one BSDF, this one has 2"
    ):
        tracer.load_scene(write(tmp_path, body))


def test_a_texture_where_a_number_goes_is_named_by_its_kind(tmp_path):
    body = SPHERE.replace(
        "</shape>",
        '<bsdf type="blendbsdf"><texture name="weight" type="checkerboard"/>'
        '<bsdf type="diffuse"/><bsdf type="diffuse"/></bsdf></shape>',
    )
    with pytest.raises(tracer.SceneError) as caught:
        tracer.load_scene(write(tmp_path, body))
    assert str(caught.value).endswith(
        "'weight': expected a finite number, got a texture of type 'checkerboard'"
    )
    assert "__where__" not in str(caught.value)


@pytest.mark.parametrize("target", ["nothere.xml", "sub"])
def test_an_include_that_cannot_be_read_names_the_including_line(tmp_path, target):
    (tmp_path / "sub").mkdir()
    path = write(tmp_path, f'<include filename="{target}"/>\n')
    line = HEAD.count("\n") + 1
    with pytest.raises(tracer.SceneError) as caught:
        tracer.load_scene(path)
    text = str(caught.value)
    assert text.startswith(f"{path}: line {line}: <include>: '{target}' ({tmp_path / target}): ")
    assert "share it" not in text


def test_an_id_used_twice_is_named_at_its_lines(tmp_path):
    body = '<bsdf type="diffuse" id="a"/>\n<bsdf type="diffuse" id="a"/>\n' + SPHERE
    line = HEAD.count("\n") + 1
    with pytest.raises(tracer.SceneError) as caught:
        tracer.load_scene(write(tmp_path, body))
    assert str(caught.value) == (
        f"{tmp_path / 's.xml'}: line {line + 1}: id or property 'a' is used twice"
        f" (first at line {line})"
    )


def test_parameters_may_be_numbers_as_in_mitsubas_load_file():
    scene = tracer.load_scene(HERE / "docs-style-first.xml", parameters={"res": 20, "spp": 4})
    assert (scene.camera.width, scene.render.spp) == (20, 4)
    with pytest.raises(TypeError, match="parameter 'res': expected a string or a number, got list"):
        tracer.load_scene(HERE / "docs-style-first.xml", parameters={"res": [20]})


def test_an_include_over_the_size_limit_says_the_files_share_it(tmp_path, monkeypatch):
    from tracer import limits

    monkeypatch.setattr(limits, "MAX_SCENE_BYTES", 2000)
    (tmp_path / "big.xml").write_text('<scene version="3.0.0"><!--' + "x" * 1500 + "--></scene>")
    path = write(tmp_path, '<include filename="big.xml"/>\n' + SPHERE)
    with pytest.raises(tracer.SceneError) as caught:
        tracer.load_scene(path)
    text = str(caught.value)
    assert f"<include>: 'big.xml' ({tmp_path / 'big.xml'}): " in text
    assert "exceed the limit" in text and text.endswith("(a scene and its includes share it)")
