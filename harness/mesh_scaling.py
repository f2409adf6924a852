"""Mesh scaling: BVH build time, render throughput and memory for 10^3..10^6 triangles,
beside Mitsuba (Embree) rendering the same mesh in the same run.

    python -m harness.mesh_scaling [--max-triangles N] [--json PATH]

The mesh is a bumpy height field (2 n^2 triangles) under one light, seen at
320x240 and 16 spp. For the largest mesh the whole `tracer render` process is
timed and its peak resident memory read from the kernel (ru_maxrss).
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import tracer
from tracer import _core
from tracer.atomic import write_bytes_atomic
from tracer.core_scene import build_core_scene
from tracer.errors import OutputError

from .errors import UsageError
from .meshgen import ply_bytes
from .output_file import claim_file

SIZES = (1_000, 10_000, 100_000, 1_000_000)
# The name the --json file carries in its folder's manifest.
WRITER = "python -m harness.mesh_scaling --json"
WIDTH, HEIGHT, SPP = 320, 240, 16
SCENE = """[scene]
title = "mesh scaling"
features = ["mesh", "point-light", "shadow"]
[camera]
position = [0, 4, -7]
look_at = [0, 0, 0]
fov = 50
width = {w}
height = {h}
[render]
spp = {spp}
[materials.ground]
color = [0.6, 0.65, 0.5]
[[lights]]
position = [-3, 6, -3]
intensity = 100.0
[[objects]]
type = "mesh"
file = "terrain.ply"
material = "ground"
"""


def terrain(triangles: int) -> tuple[np.ndarray, np.ndarray]:
    """A bumpy n x n height field over [-4, 4]^2 with about `triangles` triangles, vectorised."""
    n = max(1, round(math.sqrt(triangles / 2)))
    xs = np.linspace(-4, 4, n + 1)
    x, z = np.meshgrid(xs, xs, indexing="ij")
    y = 0.3 * np.sin(2.3 * x) * np.cos(1.9 * z) + 0.15 * np.sin(5.1 * (x + z))
    verts = np.stack([x, y, z], -1).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    a = (i * (n + 1) + j).ravel()
    b, c, d = a + n + 1, a + n + 2, a + 1
    faces = np.concatenate([np.stack([a, d, c], 1), np.stack([a, c, b], 1)]).astype(np.int32)
    return verts, faces


def _scene_dir(triangles: int, folder: Path) -> Path:
    v, f = terrain(triangles)
    write_bytes_atomic(folder / "terrain.ply", ply_bytes(v, f))
    path = folder / "scene.toml"
    path.write_text(SCENE.format(w=WIDTH, h=HEIGHT, spp=SPP))
    return path


def measure(triangles: int, with_mitsuba: bool = True) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        path = _scene_dir(triangles, Path(tmp))
        scene = tracer.load_scene(path)
        count = len(scene.objects[0].faces)
        start = time.perf_counter()
        core = build_core_scene(scene)
        build = time.perf_counter() - start
        stats = _core.stats(core)
        tracer.render(scene, spp=1)  # warm-up
        result = tracer.render(scene)
        row = {
            "triangles": count,
            "build_seconds": build,
            "bvh_nodes": stats["bvh_nodes"],
            "core_bytes_per_triangle": (stats["bvh_bytes"] + stats["triangle_bytes"]) / count,
            "render_seconds": result.seconds,
            "mrays_per_second": result.rays / result.seconds / 1e6,
            "ns_per_ray_per_core": result.seconds * 2 / result.rays * 1e9,
        }
        if with_mitsuba:
            row |= _mitsuba(scene)
        return row


def _mitsuba(scene: tracer.Scene) -> dict:
    from reference import render_reference

    render_reference(scene, spp=1)  # warm-up: JIT compilation
    ref = render_reference(scene, spp=SPP)
    return {"mitsuba_render_seconds": ref.seconds}


def whole_process(triangles: int) -> dict:
    """`tracer render` of the mesh scene as a fresh process: wall time and peak memory."""
    with tempfile.TemporaryDirectory() as tmp:
        path = _scene_dir(triangles, Path(tmp))
        code = (
            "import resource, sys; from harness.cli import main; rc = main(sys.argv[1:]); "
            "print('maxrss_kb', resource.getrusage(resource.RUSAGE_SELF).ru_maxrss); sys.exit(rc)"
        )
        start = time.perf_counter()
        out = subprocess.run(
            [sys.executable, "-c", code, "render", str(path), "-o", f"{tmp}/out.npy"],
            capture_output=True,
            text=True,
            check=True,
        )
        seconds = time.perf_counter() - start
    rss = int(out.stdout.split("maxrss_kb")[1].split()[0])
    return {"triangles": triangles, "process_seconds": seconds, "peak_rss_mb": rss / 1024}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max-triangles", type=int, default=SIZES[-1])
    parser.add_argument("--no-mitsuba", action="store_true")
    parser.add_argument("--json")
    args = parser.parse_args(argv)
    out = None
    if args.json:
        try:
            out = claim_file(args.json, "--json", WRITER)  # before the minutes of measuring
        except (OutputError, UsageError) as err:
            print(f"{parser.prog}: error: {err}", file=sys.stderr)
            return 2
    rows = []
    print(f"{'triangles':>10s} {'build s':>8s} {'B/tri':>6s} {'render s':>9s} {'Mrays/s':>8s}"
          f" {'ns/ray':>7s} {'Mitsuba s':>9s}")  # fmt: skip
    for size in (s for s in SIZES if s <= args.max_triangles):
        r = measure(size, not args.no_mitsuba)
        rows.append(r)
        print(
            f"{r['triangles']:10d} {r['build_seconds']:8.3f} {r['core_bytes_per_triangle']:6.1f}"
            f" {r['render_seconds']:9.3f} {r['mrays_per_second']:8.2f}"
            f" {r['ns_per_ray_per_core']:7.0f}"
            f" {r.get('mitsuba_render_seconds', float('nan')):9.3f}"
        )
    big = whole_process(args.max_triangles)
    print(f"whole process, {big['triangles']} triangles at {WIDTH}x{HEIGHT} {SPP} spp: "
          f"{big['process_seconds']:.1f} s, peak memory {big['peak_rss_mb']:.0f} MB")  # fmt: skip
    if out is not None:
        out.write_bytes(json.dumps({"rows": rows, "process": big}, indent=1).encode())
    return 0


if __name__ == "__main__":
    sys.exit(main())
