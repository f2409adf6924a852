"""A `SceneResult` as JSON and back, images aside: what a results store keeps of a scene.

`result_json` writes every field but the images (NaN as null, as JSON has no
NaN); `result_from_json` rebuilds an equal result, its images from the mapping
given (a store loads them only when the report asks).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, fields
from typing import Any

import numpy as np

from .conform import FeatureVerdict, SceneResult
from .gates import Limits
from .metrics import Metrics
from .noise_gate import Bias, Excess
from .results import finite_json

_TUPLES = ("features", "failures", "warnings", "faults")
_FIGURES = ("overall", "overall_predicted")
_TESTS = {"overall_bias": Bias, "overall_excess": Excess}


def result_json(s: SceneResult) -> dict[str, Any]:
    """Every field of `s` but `images`, JSON-ready."""
    out = {f.name: getattr(s, f.name) for f in fields(s) if f.name not in ("images", "verdicts")}
    for name in ("limits", *_FIGURES, *_TESTS):
        value = out[name]
        out[name] = None if value is None else asdict(value)
    out["verdicts"] = {name: asdict(v) for name, v in s.verdicts.items()}
    return finite_json(out)


def _float(x: Any) -> float:
    return math.nan if x is None else float(x)


def _metrics(d: dict | None) -> Metrics | None:
    if d is None:
        return None
    return Metrics(
        int(d["pixels"]), *(_float(d[k]) for k in Metrics.__dataclass_fields__ if k != "pixels")
    )


def _test(kind: type, d: dict | None):
    if d is None:
        return None
    names = list(kind.__dataclass_fields__)
    return kind(*(_float(d[n]) for n in names[:-1]), bool(d[names[-1]]))


def _verdict(d: dict) -> FeatureVerdict:
    return FeatureVerdict(
        feature=d["feature"],
        passed=bool(d["passed"]),
        metrics=_metrics(d["metrics"]),
        pixels_tracer=int(d["pixels_tracer"]),
        pixels_reference=int(d["pixels_reference"]),
        failures=tuple(d["failures"]),
        predicted=_metrics(d["predicted"]),
        bias=_test(Bias, d["bias"]),
        excess=_test(Excess, d["excess"]),
    )


def result_from_json(d: dict[str, Any], images: Mapping[str, np.ndarray]) -> SceneResult:
    """The `SceneResult` that `result_json` wrote, with `images` as its images."""
    kw = dict(d)
    for name in _TUPLES:
        kw[name] = tuple(kw[name])
    kw["limits"] = Limits(**kw["limits"])
    for name in _FIGURES:
        kw[name] = _metrics(kw[name])
    for name, kind in _TESTS.items():
        kw[name] = _test(kind, kw[name])
    kw["verdicts"] = {name: _verdict(v) for name, v in kw["verdicts"].items()}
    for name in ("exposure", "tracer_seconds", "reference_seconds"):
        kw[name] = _float(kw[name])
    return SceneResult(**kw, images=images)
