"""Every string of the report's inputs lands escaped: hostile markup in each string of a
bench record, a hard-case table and a scene stays text, and control characters show as
escapes instead of reaching the page raw."""

import json
import re
from html.parser import HTMLParser

from markupsafe import escape

from harness.report import write_report

from .report_fixture import scene_result, suite_of, write_bench, write_hard_cases

PAYLOADS = ("<script>alert(1)</script>", '"><img src=x onerror=alert(2)>', "</script><!--")


def _hostile(text: str) -> str:
    """The same hostile text for the same original, so names that refer to each other
    (a column and a figure's key, a renderer and the fastest one) still match."""
    return PAYLOADS[len(text) % len(PAYLOADS)] + text


def plant(value, shape, planted: list[str]):
    """`value` with every string its shape declares a string (values and map keys) hostile;
    constants (schema names, "inf") are left as they are."""
    from harness import json_shape as js

    def hostile(text: str) -> str:
        planted.append(_hostile(text))
        return planted[-1]

    if isinstance(shape, js.Str) or (
        isinstance(shape, js.Either) and isinstance(value, str) and any(
            isinstance(s, js.Str) for s in shape.shapes
        )
    ):  # fmt: skip
        return hostile(value)
    if isinstance(shape, js.ListOf):
        return [plant(v, shape.item, planted) for v in value]
    if isinstance(shape, js.MapOf):
        return {hostile(k): plant(v, shape.value, planted) for k, v in value.items()}
    if isinstance(shape, js.Obj):
        shapes = {**shape.required, **shape.optional}
        return {k: plant(v, shapes[k], planted) for k, v in value.items()}
    return value


class _Tags(HTMLParser):
    """The elements and attributes a browser would build from the page."""

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.tags: list[tuple[str, dict]] = []

    def handle_starttag(self, tag, attrs):
        self.tags.append((tag, dict(attrs)))


def _hostile_inputs(tmp_path, monkeypatch):
    from harness.bench_schema import BENCH_SHAPE
    from harness.hardcases.table import TABLE_SHAPE
    from harness.report_inputs import read_report_inputs

    planted: list[str] = []
    files = {}
    for name, shape, write in (
        ("bench.json", BENCH_SHAPE, lambda p: write_bench(monkeypatch, p)),
        ("hard-cases.json", TABLE_SHAPE, write_hard_cases),
    ):
        path = tmp_path / name
        write(path)
        path.write_text(json.dumps(plant(json.loads(path.read_text()), shape, planted)))
        files[name] = path
    return read_report_inputs(files["bench.json"], files["hard-cases.json"]), planted


def test_hostile_strings_in_every_input_stay_text(tmp_path, monkeypatch):
    inputs, planted = _hostile_inputs(tmp_path, monkeypatch)
    assert len(planted) > 60 and all(any(p.startswith(x) for p in planted) for x in PAYLOADS)
    scene = scene_result("s", PAYLOADS[0], True, f"scenes/{PAYLOADS[1]}.toml", PAYLOADS[2])
    suite, record = suite_of([scene])
    page = write_report(suite, record, tmp_path / "report", inputs=inputs).read_text()

    parser = _Tags()
    parser.feed(page)
    scripts = [t for t, _ in parser.tags if t == "script"]
    handlers = [(t, a) for t, a in parser.tags for name in a if name.startswith("on")]
    foreign = [a.get("src") for t, a in parser.tags if t == "img"]
    assert scripts == ["script"] and handlers == []
    assert all(src.startswith(("images/", "data:")) for src in foreign), foreign
    assert page.count("</script>") == 1 and "<!--" not in page
    assert not any(p in page for p in PAYLOADS)
    # They were shown, as text: the bench scene's title, a renderer in the plot, the
    # specialisation, a hard case, its setup and a column, the scene's own texts.
    for original in (
        "Bench <scene>",
        "tracer",
        "mitsuba-stratified",
        "no shadow rays (lone sphere)",
        "far-sphere-1e4",
        "rays along a plane",
        "robust-epsilon",
        "3.9.1",
    ):
        assert escape(_hostile(original)) in page, original
    for payload in PAYLOADS:
        assert escape(payload) in page


def test_the_only_script_is_our_own(tmp_path, monkeypatch):
    from harness.report import TEMPLATES

    inputs, _ = _hostile_inputs(tmp_path, monkeypatch)
    suite, record = suite_of([scene_result("s", PAYLOADS[2], False)])
    page = write_report(suite, record, tmp_path / "report", inputs=inputs).read_text()
    body = re.findall(r"<script>(.*?)</script>", page, re.S)
    assert body == [(TEMPLATES / "report.js").read_text()]


def test_newlines_and_terminal_escapes_show_as_escapes(tmp_path):
    title = "two\nlines \x1b[31mred\x1b[0m"
    path = "scenes/new\nline\x1b[2J.toml"
    scene = scene_result("s", title, True, path, "bell\x07 and NUL\x00")
    scene.failures = (*scene.failures, "image: SSIM \x1b[1mlow\x1b[0m\r")
    suite, record = suite_of([scene])
    page = write_report(suite, record, tmp_path / "report").read_text()
    raw = sorted({c for c in page if ord(c) < 0x20 and c not in "\n\t" or 0x7F <= ord(c) < 0xA0})
    assert raw == []
    heading = re.search(r"<h2><a class=\"permalink\"[^>]*>#</a> (.*?) <span", page).group(1)
    assert heading == r"two\nlines \x1b[31mred\x1b[0m"
    assert r"<code>scenes/new\nline\x1b[2J.toml</code>" in page
    assert r"<li>image: SSIM \x1b[1mlow\x1b[0m\r</li>" in page
    assert r"bell\x07 and NUL\x00" in page
