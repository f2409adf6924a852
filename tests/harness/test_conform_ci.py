"""`tracer conform --junit FILE` and `--github`: what a CI server reads of a run.

The per-scene work is replaced by synthetic results (`report_fixture`), so no
renderer runs; the JUnit file is validated against the Jenkins JUnit schema
(`junit_jenkins.xsd`) with xmlschema.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

import harness.commands.conform as command
from harness.cli import main

from .report_fixture import scene_result

SCENE = Path(__file__).parents[2] / "scenes" / "sphere-one-light.toml"
SCHEMA = Path(__file__).parent / "junit_jenkins.xsd"
HOSTILE = "a<&\"b'>.toml"  # every character XML must escape, in a scene's file name


@pytest.fixture
def judged(monkeypatch):
    """Scenes named broken*.toml fail their gates, crash*.toml crash, the others pass."""

    def conform_scene(scene, **kwargs):
        stem = Path(scene.path).stem
        if stem.startswith("crash"):
            raise RuntimeError("a bug of ours")
        return scene_result(stem, stem, stem.startswith("broken"), path=str(scene.path))

    monkeypatch.setattr(command, "conform_scene", conform_scene)


def _scenes(folder: Path, *names: str) -> list[str]:
    folder.mkdir(exist_ok=True)
    for name in names:
        (folder / name).write_text(SCENE.read_text())
    return [str(folder / n) for n in names]


def _validate(path: Path) -> ET.Element:
    xmlschema = pytest.importorskip("xmlschema")
    xmlschema.XMLSchema(SCHEMA).validate(str(path))
    return ET.parse(path).getroot()


def _cases(root: ET.Element, suite: str) -> dict[str, ET.Element]:
    return {c.get("name"): c for c in root.find(f"testsuite[@name='{suite}']").iter("testcase")}


def test_junit_has_a_testcase_per_scene_and_per_feature(tmp_path, judged, capsys):
    scenes = _scenes(tmp_path / "suite", HOSTILE, "broken.toml")
    out = tmp_path / "junit.xml"
    assert main(["conform", *scenes, "--junit", str(out)]) == 1
    root = _validate(out)
    cases = _cases(root, "conform.scenes")
    assert set(cases) == {HOSTILE, "broken.toml"}
    assert cases[HOSTILE].find("failure") is None
    failure = cases["broken.toml"].find("failure")
    # The message names the metric, its value and the gate.
    assert re.fullmatch(r"image: SSIM 0\.\d{5} < 0\.999", failure.get("message"))
    assert "image: Delta E mean 0.7300 > 0.05" in failure.text
    assert "reproduce: tracer conform " in failure.text and "seed 0" in failure.text
    features = _cases(root, "conform.features")
    assert set(features) == {"sphere"}
    assert features["sphere"].find("failure").get("message").startswith("broken.toml: image: ")
    assert root.get("tests") == "3" and root.get("failures") == "2"


def test_junit_of_a_passing_run_has_no_failure_and_exits_0(tmp_path, judged):
    out = tmp_path / "junit.xml"
    assert main(["conform", *_scenes(tmp_path / "s", "fine.toml"), "--junit", str(out)]) == 0
    root = _validate(out)
    assert root.get("failures") == "0" and root.get("errors") == "0"
    assert len(list(root.iter("testcase"))) == 2


def test_a_scene_that_crashed_is_an_error_and_exits_3(tmp_path, judged):
    out = tmp_path / "junit.xml"
    scenes = _scenes(tmp_path / "s", "crash.toml", "broken.toml")
    assert main(["conform", *scenes, "--junit", str(out)]) == 3
    error = _cases(_validate(out), "conform.scenes")["crash.toml"].find("error")
    assert "RuntimeError: a bug of ours" in error.get("message")


def test_characters_xml_cannot_hold_are_escaped_visibly(tmp_path):
    from harness.conform import SuiteResult
    from harness.junit import junit_xml

    bad = scene_result("x", "x", True, path=str(tmp_path / "x\x01.toml"))
    bad.failures = ("image: bell \x07 and \udcff",)
    root = ET.fromstring(junit_xml(SuiteResult([bad], 1.0)))
    case = root.find("testsuite/testcase")
    assert case.get("name") == "x\\x01.toml"
    assert case.find("failure").get("message") == "image: bell \\x07 and \\udcff"


@pytest.mark.parametrize(
    "where, message",
    [
        ("scene", "is an input of this run"),
        ("json", "is the --json file too"),
        ("report", "the --report folder writes index.html"),
    ],
)
def test_junit_is_checked_before_rendering(tmp_path, monkeypatch, capsys, where, message):
    monkeypatch.setattr(command, "_judge", lambda task: pytest.fail("rendered first"))
    (scene,) = _scenes(tmp_path / "s", "one.toml")
    before = Path(scene).read_bytes()
    args = ["conform", scene, "--json", str(tmp_path / "r.json")]
    junit = {"scene": scene, "json": str(tmp_path / "r.json"), "report": ""}[where]
    if where == "report":
        args += ["--report", str(tmp_path / "rep")]
        junit = str(tmp_path / "rep" / "index.html")
    assert main([*args, "--junit", junit]) == 2
    assert message in capsys.readouterr().err
    assert Path(scene).read_bytes() == before


def test_junit_is_written_atomically_through_the_folder_manifest(tmp_path, judged):
    report = tmp_path / "rep"
    scenes = _scenes(tmp_path / "s", "fine.toml")
    args = ["conform", *scenes, "--report", str(report), "--junit", str(report / "junit.xml")]
    assert main(args) == 0
    assert main(args) == 0  # the folder, junit.xml included, is still the tool's own
    assert "junit.xml" in (report / ".tracer-manifest.json").read_text()
    assert not [p for p in report.iterdir() if p.name.startswith(".tracer-tmp")]


def test_github_prints_annotations_and_appends_the_step_summary(
    tmp_path, judged, monkeypatch, capsys
):
    summary = tmp_path / "summary.md"
    summary.write_text("earlier step\n")
    monkeypatch.setenv("GITHUB_STEP_SUMMARY", str(summary))
    scenes = _scenes(tmp_path / "s", "broken.toml", "fine|<b>.toml")
    assert main(["conform", *scenes, "--github"]) == 1
    errors = [x for x in capsys.readouterr().out.splitlines() if x.startswith("::error")]
    assert len(errors) == 1
    head, _, message = errors[0][len("::error ") :].partition("::")
    assert head.startswith("file=") and "broken.toml" in head and ",title=" in head
    assert message.startswith("image: SSIM ") and "%0Areproduce: tracer conform" in message
    text = summary.read_text()
    assert text.startswith("earlier step\n")
    assert "1 passed, 1 failed" in text and "fine&#124;&lt;b&gt;.toml" in text


def test_github_without_a_summary_file_only_annotates(tmp_path, judged, monkeypatch, capsys):
    monkeypatch.delenv("GITHUB_STEP_SUMMARY", raising=False)
    assert main(["conform", *_scenes(tmp_path / "s", "fine.toml"), "--github"]) == 0
    assert "::error" not in capsys.readouterr().out
