"""The report's data model, its escaping and its atomic folder."""

import json

import numpy as np
from PIL import Image

from harness.colormap import ramp
from harness.report import build_report, render_html, worst_region, write_report
from harness.results import SCHEMA, SCHEMA_VERSION

from .report_fixture import HOSTILE_TITLE, synthetic_suite


def test_worst_region_finds_the_planted_difference():
    de = np.zeros((60, 80))
    de[40:50, 10:20] = 3.0
    x, y, w, h = worst_region(de)
    assert x <= 10 and x + w >= 20 - 1 and y <= 40 and y + h >= 50 - 1


def test_data_model_counts_and_matrix(tmp_path):
    suite, record = synthetic_suite()
    report = build_report(suite, record, tmp_path)
    good, bad = (s["id"] for s in record["scenes"])
    assert (report.passed, report.failed) == (1, 1)
    assert report.matrix["sphere"][good].verdict == "pass"
    assert report.matrix["sphere"][bad].verdict == "fail"
    assert {p.name for p in tmp_path.iterdir()} >= {f"{bad}.delta_e.png", f"{good}.tracer.png"}


def test_failures_only_leaves_passing_scenes_out(tmp_path):
    suite, record = synthetic_suite()
    report = build_report(suite, record, tmp_path, failures_only=True)
    assert [s.id for s in report.scenes] == [record["scenes"][1]["id"]]


def test_scene_text_is_escaped(tmp_path):
    suite, record = synthetic_suite()
    html = render_html(build_report(suite, record, tmp_path))
    assert HOSTILE_TITLE not in html
    assert "&lt;script&gt;window.__pwned = 1&lt;/script&gt;" in html
    assert "<b>description</b>" not in html
    assert html.count("<script>") == 1  # ours alone


def test_write_report_replaces_its_own_files(tmp_path):
    suite, record = synthetic_suite()
    out = tmp_path / "report"
    write_report(suite, record, out)
    (stale,) = (out / "images").glob("good-scene-*.tracer.png")  # named by the scene's id
    index = write_report(suite, record, out, failures_only=True)  # good-scene left out
    assert index.exists() and not stale.exists()
    results = json.loads((out / "results.json").read_text())
    assert results["schema"] == SCHEMA and results["schema_version"] == SCHEMA_VERSION
    assert [p.name for p in tmp_path.iterdir()] == ["report"]  # no temporary left
    assert sorted(p.name for p in out.iterdir()) == [
        ".tracer-manifest.json",
        "images",
        "index.html",
        "results.json",
    ]


def test_hard_case_table_is_shown_and_escaped(tmp_path):
    suite, record = synthetic_suite()
    hard = {
        "schema": "whitted-hard-cases",
        "schema_version": 1,
        "mitsuba_version": "3.9.1",
        "variant": "llvm_ad_rgb",
        "columns": ["tracer", "mitsuba"],
        "cases": [
            {
                "name": "far-sphere-1e4",
                "setup": "<b>rays</b>",
                "unit": "%",
                "figures": {"tracer": 0.0, "mitsuba": "inf"},
                "tracer_passes": True,
            }
        ],
    }
    html = render_html(build_report(suite, record, tmp_path, hard_cases=hard))
    assert "far-sphere-1e4" in html and "&lt;b&gt;rays&lt;/b&gt;" in html
    assert "<td>inf</td>" in html and "<td>0</td>" in html


def test_the_page_names_no_network_resource(tmp_path):
    import re

    suite, record = synthetic_suite()
    html = render_html(build_report(suite, record, tmp_path))
    # Every src/href is a local file, a data: URI or an in-page anchor.
    refs = re.findall(r'(?:src|href)="([^"]*)"', html)
    assert refs and all(r.startswith(("images/", "data:", "#")) for r in refs), refs
    assert "http://" not in html and "https://" not in html and "//cdn" not in html


def test_each_scene_page_shows_its_flip_map_beside_delta_e_and_ssim(tmp_path):
    suite, record = synthetic_suite()
    index = write_report(suite, record, tmp_path / "report")
    html = index.read_text()
    for s, page in zip(suite.scenes, record["scenes"], strict=True):
        flip_png = index.parent / "images" / f"{page['id']}.flip.png"
        shown = np.asarray(Image.open(flip_png).convert("RGB"))
        assert (shown == ramp(s.images["flip"])).all()  # the scene's own map, not a stand-in
        assert f'src="images/{flip_png.name}"' in html
    assert html.count('alt="FLIP map"') == len(suite.scenes)
    assert "LDR-FLIP, 67 ppd" in html
    # The broken scene's planted difference shows in its FLIP figure.
    good, bad = (s.overall.flip for s in suite.scenes)
    assert good == 0.0 < bad
