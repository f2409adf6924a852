"""The speed issue's absolute targets, measured and printed: camera rays per second on
eight spheres, how the cost per sample grows with the number of spheres, and a
1,000-sphere 1080p scene rendered by a whole `tracer render` process.

    python -m harness.speed_targets [--json PATH] [--counts 10 100 2000]

1. `scenes/bench/targets/eight-spheres.toml` (1920x1080, 16 spp, one light,
   max_depth 1): W x H x spp / render wall time, shadow rays included, on one
   thread and on all cores.
2. Sphere crowds at fixed screen coverage (radius ~ 1 / sqrt(N), so N spheres
   cover about the same pixels), 4 lights, every tenth sphere a mirror, a floor
   reflecting 20%, max_depth 4, 640x360 at 16 spp: nanoseconds per sample for each
   N, and the ratio of the largest N's to the smallest's (target: at most 4 from
   10 to 2,000 spheres).
3. The crowd of 1,000 at 1920x1080, 16 spp, as a fresh `tracer render` process
   (import, load, build, render, write): wall seconds (target: under 10).

Every timing is the best of `--repeats` renders after a warm-up, and the CPU steal
of the run is printed with the machine's core count.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import tracer
from tracer.errors import OutputError

from .cpu_steal import cpu_ticks, steal_fraction
from .errors import UsageError
from .output_file import claim_file
from .suite import bench_dir

WRITER = "python -m harness.speed_targets --json"
COUNTS = (10, 30, 100, 300, 1000, 2000)
CROWD_WIDTH, CROWD_HEIGHT, SPP = 640, 360, 16
BIG_COUNT, BIG_WIDTH, BIG_HEIGHT = 1000, 1920, 1080
# The crowd's spheres sit in a square of this half-side on the floor; a sphere's
# radius is CROWD_RADIUS * sqrt(10 / N), so N of them cover about the same area.
CROWD_HALF_SIDE, CROWD_RADIUS = 4.0, 0.9


def eight_spheres() -> Path:
    return bench_dir() / "targets" / "eight-spheres.toml"


def crowd_spec(count: int, width: int, height: int, seed: int = 1) -> dict:
    """`count` spheres at fixed screen coverage over a floor, in the scene format's tree."""
    rng = np.random.default_rng(seed)
    radius = CROWD_RADIUS * np.sqrt(10.0 / count)
    xz = rng.uniform(-CROWD_HALF_SIDE, CROWD_HALF_SIDE, (count, 2))
    y = rng.uniform(radius, 2.5, count)
    objects: list[dict] = [{"type": "plane", "normal": [0, 1, 0], "d": 0.0, "material": "floor"}]
    for i in range(count):
        centre = [float(xz[i, 0]), float(y[i]), float(xz[i, 1])]
        material = "mirror" if i % 10 == 0 else f"m{i % 4}"
        objects.append({"type": "sphere", "center": centre, "radius": float(radius),
                        "material": material})  # fmt: skip
    lights = [
        {"position": [x, 7.0, z], "color": c, "intensity": 40.0}
        for x, z, c in ((-5, -5, [1, 0.9, 0.8]), (5, -4, [0.8, 0.9, 1]), (0, 6, [1, 1, 1]),
                        (-6, 3, [0.9, 1, 0.8]))
    ]  # fmt: skip
    return {
        "scene": {
            "title": f"{count} spheres at fixed screen coverage",
            "features": [
                "sphere",
                "plane",
                "point-light",
                "multi-light",
                "coloured-light",
                "shadow",
                "reflection",
            ],
        },  # fmt: skip
        "camera": {
            "position": [0, 6, -11],
            "look_at": [0, 0.5, 0],
            "fov": 50,
            "width": width,
            "height": height,
        },  # fmt: skip
        "render": {"spp": SPP, "max_depth": 4},
        "materials": {
            "floor": {"color": [0.6, 0.6, 0.6], "reflectivity": 0.2},
            "mirror": {"color": [0, 0, 0], "reflectivity": 1.0, "mirror_color": [0.9, 0.9, 0.9]},
            "m0": {"color": [0.8, 0.3, 0.2]},
            "m1": {"color": [0.2, 0.7, 0.3]},
            "m2": {"color": [0.3, 0.4, 0.9]},
            "m3": {"color": [0.8, 0.8, 0.3]},
        },
        "lights": lights,
        "objects": objects,
    }


def _best(render, repeats: int) -> tracer.RenderResult:
    render()  # warm-up
    runs = [render() for _ in range(repeats)]
    return min(runs, key=lambda r: r.seconds)


def camera_rays(repeats: int) -> dict:
    scene = tracer.load_scene(eight_spheres())
    cam, spp = scene.camera, scene.render.spp
    samples = cam.width * cam.height * spp
    one = _best(lambda: tracer.render(scene, threads=1), repeats)
    every = _best(lambda: tracer.render(scene), repeats)
    return {
        "scene": eight_spheres().name,
        "samples": samples,
        "msamples_per_second_1_thread": samples / one.seconds / 1e6,
        "msamples_per_second": samples / every.seconds / 1e6,
        "scaling": one.seconds / every.seconds,
    }


def scaling(counts: list[int], repeats: int) -> list[dict]:
    rows = []
    for n in counts:
        scene = tracer.load_dict(crowd_spec(n, CROWD_WIDTH, CROWD_HEIGHT))
        result = _best(lambda: tracer.render(scene), repeats)  # noqa: B023
        samples = CROWD_WIDTH * CROWD_HEIGHT * SPP
        rows.append({"spheres": n, "seconds": result.seconds,
                     "ns_per_sample": result.seconds / samples * 1e9})  # fmt: skip
    return rows


def whole_process() -> dict:
    """A fresh `tracer render` of the 1,000-sphere crowd at 1080p: wall seconds."""
    with tempfile.TemporaryDirectory(prefix="speed-targets-") as tmp:
        path = Path(tmp) / "spheres-1000.toml"
        path.write_text(_toml(crowd_spec(BIG_COUNT, BIG_WIDTH, BIG_HEIGHT)))
        start = time.perf_counter()
        subprocess.run(
            [sys.executable, "-m", "harness.cli", "render", "-q", str(path), "-o",
             f"{tmp}/out.exr"],
            check=True,
        )  # fmt: skip
        return {"spheres": BIG_COUNT, "size": [BIG_WIDTH, BIG_HEIGHT], "spp": SPP,
                "process_seconds": time.perf_counter() - start}  # fmt: skip


def _toml(spec: dict) -> str:
    """The crowd as a scene file (the tree has only tables, arrays of tables and values)."""

    def value(v) -> str:
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, str):
            return json.dumps(v)
        if isinstance(v, list):
            return "[" + ", ".join(value(x) for x in v) + "]"
        return repr(v)

    lines = []
    for section in ("scene", "camera", "render"):
        lines += [f"[{section}]", *(f"{k} = {value(v)}" for k, v in spec[section].items())]
    for name, body in spec["materials"].items():
        lines += [f"[materials.{name}]", *(f"{k} = {value(v)}" for k, v in body.items())]
    for table in ("lights", "objects"):
        for body in spec[table]:
            lines += [f"[[{table}]]", *(f"{k} = {value(v)}" for k, v in body.items())]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m harness.speed_targets",
                                     description=__doc__.splitlines()[0])  # fmt: skip
    parser.add_argument("--counts", type=int, nargs="+", default=list(COUNTS))
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json")
    args = parser.parse_args(argv)
    out = None
    if args.json:
        try:
            out = claim_file(args.json, "--json", WRITER)
        except (OutputError, UsageError) as err:
            print(f"{parser.prog}: error: {err}", file=sys.stderr)
            return 2
    start = cpu_ticks()
    print(f"machine: {os.cpu_count()} cores; tracer {tracer.__version__}")
    cam = camera_rays(args.repeats)
    print(f"{cam['scene']}: {cam['msamples_per_second']:.1f} M camera rays/s on all cores, "
          f"{cam['msamples_per_second_1_thread']:.1f} on one ({cam['scaling']:.2f}x)")  # fmt: skip
    rows = scaling(sorted(args.counts), args.repeats)
    print(f"{'spheres':>8s} {'seconds':>8s} {'ns/sample':>10s}")
    for r in rows:
        print(f"{r['spheres']:8d} {r['seconds']:8.3f} {r['ns_per_sample']:10.1f}")
    growth = rows[-1]["ns_per_sample"] / rows[0]["ns_per_sample"]
    print(f"cost per sample, {rows[-1]['spheres']} against {rows[0]['spheres']} spheres: "
          f"{growth:.2f}x")  # fmt: skip
    big = whole_process()
    print(f"whole process, {BIG_COUNT} spheres at {BIG_WIDTH}x{BIG_HEIGHT}, {SPP} spp: "
          f"{big['process_seconds']:.2f} s")  # fmt: skip
    steal = steal_fraction(start)
    print("cpu steal: " + ("unknown" if steal is None else f"{100 * steal:.1f}%"))
    if out is not None:
        record = {"camera_rays": cam, "scaling": rows, "growth": growth, "process": big,
                  "steal": steal}  # fmt: skip
        out.write_bytes(json.dumps(record, indent=1).encode())
    return 0


if __name__ == "__main__":
    sys.exit(main())
