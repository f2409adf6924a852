"""Scene ids: unique in a report although file names share a slug, the same in every run."""

import json
import re

from harness.report import write_report

from .report_fixture import scene_result, suite_of

# File names that give one slug: in two folders, and a space, a dash, an underscore.
SAME_SLUG = ("d1/scene.toml", "d2/scene.toml", "a b.toml", "a-b.toml", "A_B.toml")


def _suite(root: str):
    return suite_of(
        [
            scene_result(f"s{i}", f"scene {i}", i % 2 == 1, f"{root}/{p}")
            for i, p in enumerate(SAME_SLUG)
        ]
    )


def test_scenes_of_one_slug_get_their_own_images_and_html_ids(tmp_path):
    suite, record = _suite("suite")
    out = tmp_path / "report"
    html = write_report(suite, record, out).read_text()
    ids = re.findall(r'<section class="scene [a-z]+" id="([^"]+)"', html)
    assert len(ids) == len(SAME_SLUG) == len(set(ids))
    assert len(list((out / "images").iterdir())) == 7 * len(SAME_SLUG)  # 7 pictures a scene
    results = json.loads((out / "results.json").read_text())
    assert [s["id"] for s in results["scenes"]] == ids
    for scene_id in ids:  # each scene's permalink and images carry its own id
        assert f'href="#{scene_id}"' in html and f'src="images/{scene_id}.tracer.png"' in html


def test_ids_are_the_same_from_another_folder_or_spelling(tmp_path, monkeypatch):
    from harness.scene_ids import HASH_CHARS, scene_ids

    first = [s["id"] for s in _suite("suite")[1]["scenes"]]
    monkeypatch.chdir(tmp_path)
    again = [s["id"] for s in _suite(str(tmp_path / "elsewhere" / "suite"))[1]["scenes"]]
    assert again == first
    assert all(re.fullmatch(rf"[a-z0-9-]+-[0-9a-f]{{{HASH_CHARS}}}", i) for i in first)
    # A run of one scene of the folder gives it the id of the whole folder's run.
    assert scene_ids(["suite/a b.toml"]) == [first[2]]


def test_ids_stay_unique_when_a_scene_is_named_twice():
    from harness.scene_ids import scene_ids

    ids = scene_ids(["x/a.toml", "x/a.toml", "x/b.toml"])
    assert len(set(ids)) == 3 and ids[1] == ids[0] + "-2"


def test_slug_keeps_letters_digits_and_dashes():
    from harness.scene_ids import slug

    assert slug("scenes/My Scene<1>.toml") == "my-scene-1"
    assert slug("scenes/<>.toml") == "scene"
