"""JUnit XML of a conformance run (`tracer conform --junit FILE`), as CI servers read it.

One ``<testsuites>`` with two ``<testsuite>``s: ``conform.scenes``, one
``<testcase>`` per scene (named by its path from the suite's folder), and
``conform.features``, one per feature verdict of the suite (a feature passes
only where every scene that declares it passes it). A gate that failed is a
``<failure>`` whose message is its first line (the metric, its value and the
gate, e.g. "shadow: bias +3.10% exceeds the gate of 0.50% ..."), with every
line and the command that reproduces the scene in its text; a scene that could
not be judged (an internal error, its time budget) is an ``<error>``. Times are
seconds with at most three decimals and the timestamp is UTC without offset, as
the Jenkins schema reads them. Every string goes through ElementTree's escaping,
and characters XML 1.0 cannot hold at all (control characters, the lone
surrogates of an undecodable file name) are written as visible Python escapes
(``\\x07``, ``\\udcff``).
"""

from __future__ import annotations

import math
import re
import socket
import xml.etree.ElementTree as ET
from datetime import UTC, datetime
from pathlib import Path

import tracer

from .build_info import build_commit
from .conform import SceneResult, SuiteResult
from .reproduce import reproduce_command
from .scene_ids import suite_root

SCENES_SUITE = "conform.scenes"
FEATURES_SUITE = "conform.features"
# Characters outside XML 1.0's Char production: no escaping can carry them.
_NOT_XML = re.compile("[^\t\n\r\x20-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]")


def xml_safe(text: object) -> str:
    """`text` with every character XML 1.0 cannot hold written as a visible escape."""
    return _NOT_XML.sub(lambda m: m.group().encode("unicode_escape").decode("ascii"), str(text))


def _seconds(value: float) -> str:
    return f"{value:.3f}" if math.isfinite(value) and value >= 0 else "0.000"


def _element(parent: ET.Element, tag: str, text: str | None = None, **attrs: object) -> ET.Element:
    child = ET.SubElement(parent, tag, {k: xml_safe(v) for k, v in attrs.items()})
    if text is not None:
        child.text = xml_safe(text)
    return child


def _scene_name(scene: SceneResult, root: Path) -> str:
    path = Path(scene.path).resolve()
    return path.relative_to(root).as_posix() if path.is_relative_to(root) else str(path)


def _scene_case(suite: ET.Element, scene: SceneResult, root: Path) -> None:
    seconds = scene.tracer_seconds + scene.reference_seconds
    case = _element(
        suite,
        "testcase",
        classname=SCENES_SUITE,
        name=_scene_name(scene, root),
        time=_seconds(seconds),
    )
    if scene.passed:
        return
    body = "\n".join([*scene.failures, f"reproduce: {reproduce_command(scene)}"])
    if scene.error is not None:
        _element(case, "error", body, message=scene.error, type="error")
    else:
        _element(case, "failure", body, message=scene.failures[0], type="gate")


def _feature_case(suite: ET.Element, feature: str, result: SuiteResult, root: Path) -> None:
    case = _element(suite, "testcase", classname=FEATURES_SUITE, name=feature, time=_seconds(0.0))
    failed = [s for s in result.scenes if feature in s.verdicts and not s.verdicts[feature].passed]
    if not failed:
        return
    lines = []
    for s in failed:
        name = _scene_name(s, root)
        lines += [f"{name}: {line}" for line in s.verdicts[feature].failures]
        lines.append(f"{name}: reproduce: {reproduce_command(s)}")
    _element(case, "failure", "\n".join(lines), message=lines[0], type="gate")


def _testsuite(parent: ET.Element, name: str, started: str) -> ET.Element:
    return _element(
        parent, "testsuite", name=name, timestamp=started, hostname=socket.gethostname()
    )


def _properties(suite: ET.Element, result: SuiteResult) -> None:
    first = result.scenes[0] if result.scenes else None
    props = _element(suite, "properties")
    values = {
        "tracer_version": tracer.__version__,
        "git_commit": build_commit() or "",
        "mitsuba_version": first.mitsuba_version if first else "",
        "planted_faults": ",".join(result.faults),
    }
    for key, value in values.items():
        _element(props, "property", name=key, value=value)


def _count(suite: ET.Element, seconds: float) -> dict[str, int]:
    cases = suite.findall("testcase")
    counts = {
        "tests": len(cases),
        "failures": sum(c.find("failure") is not None for c in cases),
        "errors": sum(c.find("error") is not None for c in cases),
        "skipped": 0,
    }
    suite.attrib.update({k: str(v) for k, v in counts.items()}, time=_seconds(seconds))
    return counts


def junit_xml(result: SuiteResult) -> bytes:
    """The JUnit XML document of a conformance run, UTF-8 with its declaration."""
    root = suite_root([s.path for s in result.scenes])
    started = datetime.now(UTC).replace(tzinfo=None).isoformat(timespec="seconds")
    top = ET.Element("testsuites", {"name": "tracer conform"})
    scenes = _testsuite(top, SCENES_SUITE, started)
    _properties(scenes, result)
    for s in result.scenes:
        _scene_case(scenes, s, root)
    features = _testsuite(top, FEATURES_SUITE, started)
    for feature in result.feature_verdicts():
        _feature_case(features, feature, result, root)
    totals = [_count(scenes, result.seconds), _count(features, 0.0)]
    for key in ("tests", "failures", "errors"):
        top.set(key, str(sum(t[key] for t in totals)))
    top.set("time", _seconds(result.seconds))
    ET.indent(top)
    return ET.tostring(top, encoding="utf-8", xml_declaration=True) + b"\n"
