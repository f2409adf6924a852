"""The report in real headless Chromium (Debian's chromium and chromium-driver, via Selenium)."""

import shutil

import pytest

from harness.report import write_report

from .report_fixture import HOSTILE_TITLE, synthetic_suite

webdriver = pytest.importorskip("selenium.webdriver")

CHROMIUM = shutil.which("chromium")
DRIVER = shutil.which("chromedriver")
if not (CHROMIUM and DRIVER):
    # CI installs both (Makefile setup): there a missing browser must fail, not skip.
    import os

    if os.environ.get("CI"):
        raise RuntimeError("CI needs chromium and chromedriver for the browser test")
    pytest.skip("chromium or chromedriver not installed", allow_module_level=True)


@pytest.fixture(scope="module")
def ids():
    return [s["id"] for s in synthetic_suite()[1]["scenes"]]


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service

    out = tmp_path_factory.mktemp("report") / "report"
    suite, record = synthetic_suite()
    index = write_report(suite, record, out)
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


def test_search_filters_by_scene_name(page):
    box = page.find_element("id", "search")
    box.send_keys("good")
    shown = len(page.execute_script(SHOWN_IDS))
    box.clear()
    page.execute_script("document.getElementById('search').dispatchEvent(new Event('input'));")
    assert shown == 1
