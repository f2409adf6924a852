"""The results envelope and a conform run's record, on made-up scene results."""

from __future__ import annotations

import json
import math

import pytest

import tracer
from harness.conform import FeatureVerdict, SceneResult, SuiteResult
from harness.gates import Limits
from harness.metrics import Metrics
from harness.results import (
    SCHEMA,
    SCHEMA_VERSION,
    conform_record,
    environment,
    finite_json,
    json_bytes,
    scene_record,
)
from harness.scene_ids import scene_ids

NAN = math.nan
FIGURES = Metrics(
    pixels=12, ssim=0.9995, delta_e_mean=0.01, delta_e_p99=0.2, delta_e_max=1.0, flip=0.003
)
EMPTY = Metrics(pixels=0, ssim=NAN, delta_e_mean=NAN, delta_e_p99=NAN, delta_e_max=NAN)
PATHS = [f"/suite/{n}.toml" for n in ("first", "second", "third")]


def result(name: str, failures: tuple[str, ...] = (), error: str | None = None) -> SceneResult:
    """A scene result with a sphere judged on 12 pixels and a shadow on none."""
    verdicts = {
        "sphere": FeatureVerdict("sphere", not failures, FIGURES, 5, 7, failures),
        "shadow": FeatureVerdict("shadow", True, EMPTY, 0, 0, ()),
    }
    return SceneResult(
        path=f"/suite/{name}.toml",
        title=name.title(),
        description="made up",
        features=("sphere", "shadow"),
        passed=not failures and error is None,
        limits=Limits(reason="why"),
        exposure=2.0,
        overall=FIGURES,
        verdicts=verdicts,
        failures=failures + ((f"error: {error}",) if error else ()),
        warnings=("clips",),
        tracer_seconds=0.25,
        reference_seconds=NAN if error else 1.5,
        reference_cached=True,
        reference_variant="llvm_ad_rgb" if name == "first" else "scalar_rgb",
        mitsuba_version="3.9.1" if name == "first" else "0.0",
        spp=16,
        reference_spp=1024,
        faults=(),
        error=error,
    )


@pytest.fixture(scope="module")
def record() -> dict:
    suite = SuiteResult(
        [result("first"), result("second", ("sphere: too dark",)), result("third", error="hung")],
        seconds=4.5,
        faults=("light-scale",),
    )
    return conform_record(suite)


def test_finite_json_turns_every_non_finite_float_into_null_at_any_depth():
    given = {"a": NAN, "b": [1.0, math.inf, (-math.inf, 2)], "c": {"d": {"e": NAN}}, "f": "n"}
    expected = {"a": None, "b": [1.0, None, [None, 2]], "c": {"d": {"e": None}}, "f": "n"}
    assert finite_json(given) == expected
    assert finite_json(True) is True and finite_json(0) == 0 and finite_json(-0.0) == 0.0


def test_json_bytes_refuse_a_non_finite_number_and_keep_the_rest():
    assert json.loads(json_bytes({"x": [1, 0.5, None]})) == {"x": [1, 0.5, None]}
    with pytest.raises(ValueError):
        json_bytes({"x": NAN})


def test_the_envelope_comes_first_in_its_order(record):
    assert list(record)[:7] == [
        "schema",
        "schema_version",
        "kind",
        "created",
        "environment",
        "faults",
        "seconds",
    ]
    assert (record["schema"], record["schema_version"], record["kind"]) == (
        SCHEMA,
        SCHEMA_VERSION,
        "conform",
    )
    assert record["faults"] == ["light-scale"] and record["seconds"] == 4.5
    assert record["created"].endswith("+00:00")  # UTC


def test_the_environment_names_the_first_scenes_mitsuba_and_this_tracer(record):
    env = record["environment"]
    assert (env["mitsuba_version"], env["mitsuba_variant"]) == ("3.9.1", "llvm_ad_rgb")
    assert env["tracer_version"] == tracer.__version__
    assert set(env["machine"]) == {"cpu", "cores", "system", "python"}
    assert environment()["mitsuba_version"] is None


def test_counts_and_verdict_of_a_run_with_a_pass_a_failure_and_an_error(record):
    assert record["passed"] is False
    assert record["counts"] == {"scenes": 3, "passed": 1, "failed": 2, "errors": 1}
    assert [s["passed"] for s in record["scenes"]] == [True, False, False]
    # A feature passes only where every scene declaring it passes it.
    assert record["features"]["sphere"]["passed"] is False
    assert record["features"]["shadow"] == {"passed": True, "scenes": PATHS}


def test_a_run_where_every_scene_passes_passes():
    assert conform_record(SuiteResult([result("first")], 1.0))["passed"] is True


def test_each_scene_keeps_its_id_figures_and_verdicts(record):
    assert [s["id"] for s in record["scenes"]] == scene_ids(PATHS)
    first = record["scenes"][0]
    assert first["gate"] == {**Limits(reason="why").as_dict(), "exposure": 2.0}
    assert first["metrics"] == FIGURES.as_dict()
    assert first["seconds"] == {"tracer": 0.25, "reference": 1.5}
    sphere = first["feature_verdicts"]["sphere"]
    assert (sphere["pixels_tracer"], sphere["pixels_reference"]) == (5, 7)
    assert sphere["delta_e_mean"] == 0.01 and sphere["predicted"] is None
    third = record["scenes"][2]
    assert third["error"] == "hung" and third["failures"] == ["error: hung"]
    assert third["seconds"]["reference"] is None  # NaN is no JSON
    assert third["feature_verdicts"]["shadow"]["ssim"] is None
    json_bytes(record)  # the whole record is valid, finite JSON


def test_scene_record_is_what_the_run_record_holds():
    r = result("second", ("sphere: too dark",))
    assert finite_json(scene_record(r, "an-id")) == {
        **conform_record(SuiteResult([r], 1.0))["scenes"][0],
        "id": "an-id",
    }
