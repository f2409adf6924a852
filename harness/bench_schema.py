"""The shape of the JSON `tracer bench --json` writes, and its reader for the report.

The file is the shared results schema (`harness.results`, kind "bench"); every
figure `finite_json` may have turned into null is declared nullable, every
other number must be finite.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from .json_input import read_json_input
from .json_shape import Bool, Const, Int, ListOf, MapOf, Num, Obj, Str, nullable
from .results import SCHEMA, SCHEMA_VERSION

_MACHINE = Obj(
    {"cpu": Str(), "cores": nullable(Int()), "system": Str(), "python": Str()},
    {"cpu_steal": nullable(Num())},
)
ENVIRONMENT_SHAPE = Obj(
    {
        "tracer_version": Str(),
        "git_commit": nullable(Str()),
        "mitsuba_version": nullable(Str()),
        "mitsuba_variant": nullable(Str()),
        "machine": _MACHINE,
    }
)
# One configuration at one spp (`harness.bench_records.Run` and its throughput).
_RUN = Obj(
    {
        "renderer": Str(),
        "spp": Int(),
        "mean_spp": Num(),
        "seconds": Num(),
        "seconds_all": ListOf(Num()),
        "compile_seconds": nullable(Num()),
        "delta_e_mean": Num(),
        "delta_e_p99": Num(),
        "ssim": Num(),
        "rays": nullable(Int()),
        "pixels": Int(),
        "msamples_per_second": nullable(Num()),
    }
)
_THROUGHPUT = Obj(
    {
        "tracer_msps": nullable(Num()),
        "mitsuba_msps": nullable(Num()),
        "ratio": Num(),
        "tracer_mrays_per_s": Num(),
        "mitsuba_compile_seconds": nullable(Num()),
        "aov_msps": nullable(Num()),
        "aov_ratio": nullable(Num()),
    }
)
_EQUAL_ERROR = Obj(
    {
        "times": MapOf(nullable(Num())),
        "fastest_mitsuba": nullable(Str()),
        "fastest_tracer": nullable(Str()),
        "speedup": nullable(Num()),
    }
)
_DERIVED = Obj(
    {"throughput": MapOf(_THROUGHPUT), "equal_error": MapOf(_EQUAL_ERROR)},
    {"thread_scaling": Num(), "virtual_over_kind": Num()},
)
_NUMERICS = Obj({"seconds": Num(), "delta_e_mean": Num(), "delta_e_p99": Num()})
_SCENE = Obj(
    {
        "path": Str(),
        "title": Str(),
        "size": ListOf(Int(), length=2),
        "has_reflection": Bool(),
        "reference_spp": Int(),
        "reference_seconds": Num(),
        "runs": ListOf(_RUN),
        "process_seconds": MapOf(Num()),
        "thread_seconds": MapOf(Num()),
        "dispatch_seconds": MapOf(Num()),
        "numerics": MapOf(_NUMERICS),
        "derived": _DERIVED,
    }
)
_SPECIALISATION = Obj(
    {
        "name": Str(),
        "scene": Str(),
        "spp": Int(),
        "seconds_on": Num(),
        "seconds_off": Num(),
        "rays_on": nullable(Int()),
        "rays_off": nullable(Int()),
        "speedup": Num(),
        "same_image": Bool(),
    }
)
# One generated scene at one spp (`harness.bench_population.spp_figures`).
_ROLES = ("tracer", "anchor", "aov")
_POPULATION_FIGURES = Obj(
    {
        "spp": Int(),
        "sampler": Str(),
        "seconds": Obj({r: Num() for r in _ROLES}),
        "msamples_per_second": Obj({r: Num() for r in _ROLES}),
        "ratio": Num(),
        "aov_ratio": Num(),
        "ratio_spread": ListOf(Num(), length=2),
        "anchor_compile_seconds": nullable(Num()),
        "anchor_aov_difference": Num(),
    }
)
# A generated scene: its manifest entry (`harness.scenegen`) and its figures per spp.
_POPULATION_SCENE = Obj(
    {
        "file": Str(),
        "index": Int(),
        "draw": Int(),
        "features": ListOf(Str()),
        "primitives": MapOf(Int()),
        "triangles": Int(),
        "lights": Int(),
        "max_depth": Int(),
        "size": ListOf(Int(), length=2),
        "spp": Int(),
        "meshes": ListOf(Str()),
        "figures": ListOf(_POPULATION_FIGURES),
    }
)
_POPULATION_SUMMARY = Obj(
    {
        "scenes": Int(),
        "median_ratio": Num(),
        "worst_ratio": Num(),
        "worst_scene": Str(),
        "worst_spread": ListOf(Num(), length=2),
        "median_aov_ratio": Num(),
        "worst_aov_ratio": Num(),
    }
)
_POPULATION = Obj(
    {
        "seed": Int(),
        "seed_text": Str(),
        "profile": Str(),
        "count": Int(),
        "spps": ListOf(Int()),
        "scenes": ListOf(_POPULATION_SCENE),
        "summary": MapOf(_POPULATION_SUMMARY),
    }
)
# The whole file, schema, version and kind first (they are checked first).
BENCH_SHAPE = Obj(
    {
        "schema": Const(SCHEMA),
        "schema_version": Const(SCHEMA_VERSION),
        "kind": Const("bench"),
        "created": Str(),
        "environment": ENVIRONMENT_SHAPE,
        "faults": ListOf(Str()),
        "seconds": Num(),
        "bench": Obj(
            {
                "spps": ListOf(Int()),
                "targets": ListOf(Num()),
                "scenes": ListOf(_SCENE),
                "specialisations": ListOf(_SPECIALISATION),
                "renderers": MapOf(Str()),
                "population": nullable(_POPULATION),
            }
        ),
    }
)


def read_bench(path: str | Path) -> dict[str, Any]:
    """A `tracer bench --json` file, read as untrusted input (`harness.json_input`).

    Raises
    ------
    tracer.SceneError
        The file is not such a record; the message names the key.
    """
    return read_json_input(path, BENCH_SHAPE)
