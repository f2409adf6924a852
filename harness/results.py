"""The one versioned JSON schema that `tracer conform`, the report and `tracer bench` share.

Top level: ``schema`` ("whitted-harness-results"), ``schema_version``, ``kind``
("conform" or "bench"), ``created`` (UTC, ISO 8601), ``environment`` (tracer
version and the git commit it was built from, `harness.build_info`; Mitsuba
version and variant; machine), ``faults`` (the planted faults of the run, empty
for a real one), ``seconds``, then the kind's own sections: for "conform",
``passed``, ``scenes`` and ``features``; for "bench", ``bench``. Each conform
scene carries its ``id`` (`harness.scene_ids`), the name of its images and
section in the report. docs/results-schema.md describes every key, the version
and the compatibility rule.
"""

from __future__ import annotations

import json
import math
import os
import platform
from collections.abc import Sequence
from dataclasses import asdict
from datetime import UTC, datetime
from pathlib import Path
from typing import TYPE_CHECKING, Any

import tracer

from .build_info import build_commit
from .conform import SceneResult, SuiteResult
from .scene_ids import scene_ids

if TYPE_CHECKING:
    from .output_file import OutputFile

SCHEMA = "whitted-harness-results"
# 2: a bench's Mitsuba runs are the anchor (plain Whitted, no AOVs) and, apart, the
# AOV integrator (`renderers`, throughput `aov_*`); a generated `population`.
SCHEMA_VERSION = 2


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def environment(mitsuba_version: str | None = None, variant: str | None = None) -> dict[str, Any]:
    """What ran: versions, commit and machine, for the header of every result."""
    return {
        "tracer_version": tracer.__version__,
        "git_commit": build_commit(),
        "mitsuba_version": mitsuba_version,
        "mitsuba_variant": variant,
        "machine": {
            "cpu": _cpu_model(),
            "cores": os.cpu_count(),
            "system": f"{platform.system()} {platform.release()}",
            "python": platform.python_version(),
        },
    }


def envelope(kind: str, env: dict[str, Any], faults: Sequence[str], seconds: float) -> dict:
    """The top of every results file, in its order; the kind's own sections follow it."""
    return {
        "schema": SCHEMA,
        "schema_version": SCHEMA_VERSION,
        "kind": kind,
        "created": datetime.now(UTC).isoformat(timespec="seconds"),
        "environment": env,
        "faults": list(faults),
        "seconds": seconds,
    }


def finite_json(x: Any) -> Any:
    """JSON has no NaN: empty-mask statistics become null."""
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {k: finite_json(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [finite_json(v) for v in x]
    return x


def _optional(figures: Any) -> dict[str, Any] | None:
    """A noise prediction or bias test as a dict; None where none was made."""
    return None if figures is None else asdict(figures)


def scene_record(s: SceneResult, scene_id: str) -> dict[str, Any]:
    """One scene's figures, under its run-wide `scene_id`."""
    return {
        "id": scene_id,
        "path": s.path,
        "title": s.title,
        "description": s.description,
        "features": list(s.features),
        "passed": s.passed,
        "error": s.error,
        "failures": list(s.failures),
        "warnings": list(s.warnings),
        "gate": {**s.limits.as_dict(), "exposure": s.exposure},
        "metrics": s.overall.as_dict(),
        "predicted": _optional(s.overall_predicted),
        "bias": _optional(s.overall_bias),
        "excess": _optional(s.overall_excess),
        "feature_verdicts": {
            f: {
                "passed": v.passed,
                "pixels_tracer": v.pixels_tracer,
                "pixels_reference": v.pixels_reference,
                "failures": list(v.failures),
                **asdict(v.metrics),
                "predicted": _optional(v.predicted),
                "bias": _optional(v.bias),
                "excess": _optional(v.excess),
            }
            for f, v in s.verdicts.items()
        },
        "spp": s.spp,
        "reference_spp": s.reference_spp,
        "seconds": {"tracer": s.tracer_seconds, "reference": s.reference_seconds},
        "reference_cached": s.reference_cached,
        "reference_store": s.reference_store,
    }


def conform_record(suite: SuiteResult) -> dict[str, Any]:
    """The results of a conformance run as one JSON-ready dict."""
    first = suite.scenes[0] if suite.scenes else None
    ids = scene_ids([s.path for s in suite.scenes])
    env = environment(
        first.mitsuba_version if first else None, first.reference_variant if first else None
    )
    return finite_json(
        {
            **envelope("conform", env, suite.faults, suite.seconds),
            "passed": suite.passed,
            "counts": {
                "scenes": len(suite.scenes),
                "passed": sum(s.passed for s in suite.scenes),
                "failed": sum(not s.passed for s in suite.scenes),
                "errors": len(suite.errors),
            },
            "scenes": [scene_record(s, i) for s, i in zip(suite.scenes, ids, strict=True)],
            "features": suite.feature_verdicts(),
        }
    )


def json_bytes(record: dict[str, Any]) -> bytes:
    """The bytes of a results file: `record` as JSON, NaN and infinity refused."""
    return json.dumps(record, indent=1, allow_nan=False).encode()


def write_json(record: dict[str, Any], out: OutputFile) -> Path:
    """Write `record` to the checked output file `out` (atomically, recorded as the tool's)."""
    return out.write_bytes(json_bytes(record))
