"""`tracer validate` warns when a scene's masks show a feature it does not declare."""

from pathlib import Path

import pytest

from harness.cli import main

SCENES = Path(__file__).parents[2] / "scenes"
# Its shadow is left undeclared on purpose: Mitsuba loses the occluder next to the light
# (the scene's description), so the shadow cannot be judged against it.
DELIBERATE = {"hard-occluder-near-light.toml": "shadow"}


def _declaring(tmp_path: Path, source: str, features: str) -> Path:
    text = (SCENES / source).read_text()
    start = text.index("features = ")
    end = text.index("\n", start)
    out = tmp_path / source
    out.write_text(text[:start] + f"features = {features}" + text[end:])
    return out


def _warnings(err: str) -> list[str]:
    return [line for line in err.splitlines() if "warning" in line]


def test_a_scene_declaring_only_its_sphere_is_warned_of_its_plane_and_shadows(tmp_path, capsys):
    scene = _declaring(tmp_path, "plane-shadow.toml", '["sphere", "point-light", "multi-light"]')
    assert main(["validate", str(scene)]) == 0
    captured = capsys.readouterr()
    assert captured.out.strip() == f"ok {scene}"
    (line,) = _warnings(captured.err)
    assert f"{scene}: its masks show plane, shadow, not declared" in line


def test_a_mirror_left_undeclared_is_named(tmp_path, capsys):
    scene = _declaring(tmp_path, "mirror-sphere.toml", '["sphere", "point-light"]')
    assert main(["validate", str(scene)]) == 0
    (line,) = _warnings(capsys.readouterr().err)
    assert "its masks show plane, shadow, reflection, not declared" in line


@pytest.mark.parametrize("path", sorted(SCENES.glob("*.toml")), ids=lambda p: p.stem)
def test_suite_scenes_declare_what_they_show(path, capsys):
    assert main(["validate", str(path)]) == 0
    warned = _warnings(capsys.readouterr().err)
    if path.name in DELIBERATE:
        (line,) = warned
        assert f"show {DELIBERATE[path.name]}, not declared" in line
    else:
        assert warned == []
