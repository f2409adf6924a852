"""The report in real headless Chromium (Debian's chromium and chromium-driver, via Selenium)."""

import json
import shutil

import pytest

from harness.report import write_report
from harness.report_inputs import read_report_inputs

from .report_fixture import HOSTILE_TITLE, synthetic_suite, write_bench, write_hard_cases

webdriver = pytest.importorskip("selenium.webdriver")

CHROMIUM = shutil.which("chromium")
DRIVER = shutil.which("chromedriver")
if not (CHROMIUM and DRIVER):
    # CI installs both (Makefile setup): there a missing browser must fail, not skip.
    import os

    if os.environ.get("CI"):
        raise RuntimeError("CI needs chromium and chromedriver for the browser test")
    pytest.skip("chromium or chromedriver not installed", allow_module_level=True)


def _hostile_inputs(folder):
    """A bench record and a hard-case table whose names carry the hostile title."""
    with pytest.MonkeyPatch.context() as monkeypatch:
        record = write_bench(monkeypatch)
    record["bench"]["scenes"][0]["title"] = HOSTILE_TITLE
    record["bench"]["scenes"][0]["runs"][0]["renderer"] = HOSTILE_TITLE
    (folder / "bench.json").write_text(json.dumps(record))
    table = json.loads(write_hard_cases(folder / "hard-cases.json").read_text())
    table["cases"][0]["setup"] = table["columns"][0] = HOSTILE_TITLE
    (folder / "hard-cases.json").write_text(json.dumps(table))
    return read_report_inputs(folder / "bench.json", folder / "hard-cases.json")


@pytest.fixture(scope="module")
def ids():
    return [s["id"] for s in synthetic_suite()[1]["scenes"]]


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service

    out = tmp_path_factory.mktemp("report") / "report"
    suite, record = synthetic_suite()
    inputs = _hostile_inputs(tmp_path_factory.mktemp("inputs"))
    index = write_report(suite, record, out, inputs=inputs)
    options = Options()
    options.binary_location = CHROMIUM
    for arg in (
        "--headless=new",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-background-networking",
    ):
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(DRIVER), options=options)
    driver.set_window_size(1400, 1000)
    driver.get(index.as_uri())
    yield driver
    driver.quit()


def test_page_loads_without_console_errors(page):
    errors = [e for e in page.get_log("browser") if e["level"] == "SEVERE"]
    assert errors == []


def test_every_image_decodes(page):
    broken = page.execute_script(
        "return Array.from(document.images)"
        ".filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.src);"
    )
    total = page.execute_script("return document.images.length;")
    assert total >= 14 and broken == []


SHOWN_IDS = (
    "return Array.from(document.querySelectorAll('section.scene'))"
    ".filter(s => s.offsetParent !== null).map(s => s.id);"
)


def test_failed_only_filter_hides_passing_scenes(page, ids):
    shown = SHOWN_IDS
    assert page.execute_script(shown) == ids
    page.find_element("id", "failed-only").click()
    assert page.execute_script(shown) == ids[1:]
    page.find_element("id", "failed-only").click()


def test_slider_changes_what_is_visible(page, ids):
    over = page.find_element("css selector", f"#{ids[1]} img.over")
    before = over.value_of_css_property("clip-path")
    page.execute_script(
        f"const s = document.querySelector('#{ids[1]} .slider'); s.value = 10;"
        "s.dispatchEvent(new Event('input'));"
    )
    after = over.value_of_css_property("clip-path")
    assert before != after and "90%" in after


def test_hostile_title_stays_text(page, ids):
    heading = page.find_element("css selector", f"#{ids[1]} h2").text
    assert "<script>" in heading and "onerror" in heading
    assert page.execute_script("return window.__pwned === undefined;")
    assert HOSTILE_TITLE.startswith("<script>")


def test_hostile_bench_and_hard_case_names_stay_text(page):
    assert HOSTILE_TITLE in page.find_element("css selector", "#bench figcaption").text
    assert HOSTILE_TITLE in page.find_element("css selector", "#bench svg").text
    assert HOSTILE_TITLE in page.find_element("css selector", "#hard-cases thead").text
    assert HOSTILE_TITLE in page.find_element("css selector", "#hard-cases td.setup").text
    assert page.execute_script("return document.scripts.length;") == 1
    assert page.execute_script("return window.__pwned === undefined;")


def test_search_filters_by_scene_name(page):
    box = page.find_element("id", "search")
    box.send_keys("good")
    shown = len(page.execute_script(SHOWN_IDS))
    box.clear()
    page.execute_script("document.getElementById('search').dispatchEvent(new Event('input'));")
    assert shown == 1
