"""`tracer bench`: speed against error, the tracer beside Mitsuba, in one run."""

from __future__ import annotations

import time
from collections.abc import Sequence
from pathlib import Path

import tracer
from tracer.atomic import quote
from tracer.outputs import scene_inputs

from ..bench import REFERENCE_SPP, SPPS, bench_scene, specialisation_runs
from ..bench_analysis import TARGET_ERRORS
from ..bench_compare import print_comparison
from ..bench_history import add_record, claim_history, history_dir, resolve
from ..bench_population import POPULATION_PROFILE, POPULATION_SPP, run_population, summary_lines
from ..bench_records import bench_record_scene
from ..bench_renderers import AOV_RENDERER, RENDERERS
from ..cpu_steal import cpu_ticks, steal_fraction
from ..errors import UsageError
from ..output_dir import OutputFolder, claim_folder
from ..output_file import OutputFile, claim_file
from ..results import envelope, environment, finite_json, json_bytes, write_json
from ..spp_option import check_spp
from ..suite import bench_dir

# The names bench's files carry in their folder's manifest.
JSON_WRITER = "tracer bench --json"
REPORT_WRITER = "tracer bench --report"


def _run_line(r: dict) -> str:
    return (
        f"  {r['renderer']:22s} {r['spp']:5d} {r['mean_spp']:8.1f} {r['seconds']:8.3f}"
        f" {r['msamples_per_second']:8.1f} {r['delta_e_mean']:8.4f} {r['delta_e_p99']:7.3f}"
        f" {r['ssim']:8.5f}"
    )


def _print_scene(record: dict) -> None:
    print(f"\n{quote(record['path'])} ({record['size'][0]}x{record['size'][1]})")
    print(f"  {'renderer':22s} {'spp':>5s} {'mean spp':>8s} {'time s':>8s} {'Msamp/s':>8s}"
          f" {'dE mean':>8s} {'dE p99':>7s} {'SSIM':>8s}")  # fmt: skip
    for r in record["runs"]:
        if r["renderer"] != AOV_RENDERER:  # in its own table below
            print(_run_line(r))
    _print_aov(record)
    d = record["derived"]
    for spp, t in d["throughput"].items():
        print(f"  throughput at {spp} spp: {_throughput_text(t)}")
    for target, e in d["equal_error"].items():
        s = e["speedup"]
        text = f"x{s:.1f} ({e['fastest_tracer']} vs {e['fastest_mitsuba']})" if s else "not reached"
        print(f"  equal-error speed-up at dE {target}: {text}")
    if "thread_scaling" in d:
        print(f"  thread scaling (1 vs all cores): x{d['thread_scaling']:.2f}")
    if "virtual_over_kind" in d:
        ds = record["dispatch_seconds"]
        print(
            f"  dispatch at 16 spp: by kind {ds['kind']:.3f} s, virtual {ds['virtual']:.3f} s"
            f" (virtual/kind x{d['virtual_over_kind']:.3f})"
        )
    for name, n in record.get("numerics", {}).items():
        print(
            f"  numerics {name:8s} at 16 spp: {n['seconds']:.3f} s,"
            f" dE mean {n['delta_e_mean']:.4f}, p99 {n['delta_e_p99']:.3f}"
        )
    p = record["process_seconds"]
    print(
        f"  whole process at 16 spp: tracer {p['tracer']:.2f} s, Mitsuba {p['mitsuba']:.2f} s"
        " (`tracer render --renderer mitsuba`: the AOV integrator)"
    )


def _throughput_text(t: dict) -> str:
    """The tracer against the anchor, its compile time apart, and against the AOV integrator."""
    text = f"tracer/Mitsuba anchor (plain Whitted, stratified) x{t['ratio']:.2f}"
    if t.get("mitsuba_compile_seconds") is not None:
        # Code generation and LLVM in the warm-up; near 0 where Dr.Jit's kernel cache held it.
        text += f" (anchor's JIT compile {t['mitsuba_compile_seconds']:.2f} s, apart)"
    if t.get("aov_ratio") is not None:
        text += f"; tracer/AOV integrator x{t['aov_ratio']:.2f}"
    return text


def _print_aov(record: dict) -> None:
    runs = [r for r in record["runs"] if r["renderer"] == AOV_RENDERER]
    if runs:
        print(f"  {RENDERERS[AOV_RENDERER]}:")
    for r in runs:
        print(_run_line(r))


def _print_specialisations(rows: list[dict]) -> None:
    if not rows:
        print("\nspecialisations: not timed (`tracer bench` with no scene times them)")
        return
    print("\nspecialisations (tracer.plan), each on and off in the same run:")
    for r in rows:
        same = "same image" if r["same_image"] else "IMAGE DIFFERS"
        print(
            f"  {r['name']:40s} {r['scene']:22s} on {r['seconds_on']:.3f} s, off"
            f" {r['seconds_off']:.3f} s: x{r['speedup']:.2f}, rays {r['rays_on']:,} vs"
            f" {r['rays_off']:,}, {same}"
        )


def _claim_outputs(
    paths: Sequence[Path], json_path: str | Path | None, report: str | Path | None
) -> tuple[OutputFolder | None, OutputFile | None]:
    """The report folder claimed and the JSON output checked, both against the inputs."""
    inputs = [f for p in paths for f in scene_inputs(tracer.load_scene(p))]
    folder = claim_folder(report, "--report") if report else None
    json_out = claim_file(json_path, "--json", JSON_WRITER, inputs) if json_path else None
    return folder, json_out


def _check_population(generate: int | None, seed: int | None) -> None:
    if generate is not None and generate < 1:
        raise UsageError(f"--generate: expected at least 1 scene, got {generate}")
    if seed is not None and generate is None:
        raise UsageError("--seed: only with --generate N (the population's seed)")
    if seed is not None and seed < 0:
        raise UsageError(f"--seed: expected an integer >= 0, got {seed}")


def run_bench(
    scenes: Sequence[str | Path] = (),
    spps: Sequence[int] = SPPS,
    json_path: str | Path | None = None,
    report: str | Path | None = None,
    reference_spp: int = REFERENCE_SPP,
    specialisations: bool | None = None,
    generate: int | None = None,
    seed: int | None = None,
    population_spps: Sequence[int] = (POPULATION_SPP,),
    profile: str = POPULATION_PROFILE,
    history: Path | None = None,
) -> dict:
    """Benchmark `scenes` (default: the suite's bench/, `harness.suite`), print the tables,
    write the JSON. The specialisations (`specialisation_runs`) are timed on suite scenes
    of their own; `specialisations` None times them only when no scene is named, so
    `tracer bench SCENE` times that scene only. With `generate`, a population of that
    many generated scenes of `seed` (drawn and printed when None) is timed after them
    at `population_spps` (`harness.bench_population`). With `history`, the record is
    added to that bench history folder (`harness.bench_history`), claimed first.
    """
    if specialisations is None:
        specialisations = not scenes
    for spp in (*spps, *population_spps):
        check_spp(spp)
    check_spp(reference_spp, "--reference-spp")
    _check_population(generate, seed)
    paths = [Path(p) for p in scenes] or sorted(bench_dir().glob("*.toml"))
    for p in paths:
        if not p.is_file():
            raise UsageError(f"{p}: no such scene file")
    folder, json_out = _claim_outputs(paths, json_path, report)  # before any render
    history_folder = claim_history(history, environment()) if history is not None else None
    start = time.perf_counter()
    ticks = cpu_ticks()
    records = []
    for p in paths:
        records.append(bench_record_scene(bench_scene(p, spps, reference_spp)))
        _print_scene(records[-1])
    rows = specialisation_runs() if specialisations else []
    _print_specialisations(rows)
    population = None
    if generate is not None:
        print()
        population = run_population(generate, seed, population_spps, profile)
        print("\n".join(summary_lines(population)))
    steal = steal_fraction(ticks)
    if steal is not None:
        print(f"CPU time taken by the host during the bench (steal): {steal:.0%}")
    try:
        from reference import variant_and_version

        variant, mitsuba_version = variant_and_version()
    except ImportError:  # no Mitsuba installed
        variant = mitsuba_version = None
    environment_record = environment(mitsuba_version, variant)
    environment_record["machine"]["cpu_steal"] = steal
    record = {
        **envelope("bench", environment_record, [], time.perf_counter() - start),
        "bench": {
            "spps": list(spps),
            "targets": list(TARGET_ERRORS),
            "scenes": records,
            "specialisations": rows,
            "renderers": dict(RENDERERS),
            "population": population,
        },
    }
    record = finite_json(record)
    if json_out is not None:
        write_json(record, json_out)
    if folder is not None:
        folder.write_files({"bench.json": json_bytes(record)}, REPORT_WRITER)
        print(
            f"bench results: {quote(Path(report) / 'bench.json')}"
            " (tracer conform --report DIR --bench FILE shows them)"
        )
    if history_folder is not None:
        print(f"bench history: {quote(add_record(history_folder, record))}")
    return record


def compare_benches(a: str, b: str, history: str | Path | None) -> bool:
    """Print bench B against bench A (files, or commits in the history); True when a
    tracer timing is significantly slower in B."""
    folder = history_dir(history)
    ea, eb = resolve(a, folder), resolve(b, folder)
    changes = print_comparison(ea.label, eb.label, ea.record, eb.record)
    return any(c.verdict == "slower" and c.renderer.startswith("tracer") for c in changes)
