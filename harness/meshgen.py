"""Meshes made in code, for scenes, tests and benchmarks: no downloads.

`python -m harness.meshgen` rewrites the small files in scenes/meshes/; tests
check that the committed files are what these functions make.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from tracer.atomic import write_bytes_atomic

SCENES_DIR = Path(__file__).resolve().parents[1] / "scenes"


def icosphere(subdivisions: int, radius: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """A closed sphere mesh, outward counter-clockwise winding; 20 * 4^k triangles."""
    t = (1 + math.sqrt(5)) / 2
    v = [
        (-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0),
        (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t),
        (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1),
    ]  # fmt: skip
    f = [
        (0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11),
        (1, 5, 9), (5, 11, 4), (11, 10, 2), (10, 7, 6), (7, 1, 8),
        (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9),
        (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1),
    ]  # fmt: skip
    verts = [np.array(p, float) / np.linalg.norm(p) for p in v]
    for _ in range(subdivisions):
        f = _subdivide(verts, f)
    return np.array(verts) * radius, np.array(f, np.int32)


def _subdivide(verts: list[np.ndarray], faces: list) -> list:
    """Split each triangle into four, new vertices pushed onto the unit sphere."""
    midpoint: dict[tuple[int, int], int] = {}

    def mid(a: int, b: int) -> int:
        key = (min(a, b), max(a, b))
        if key not in midpoint:
            m = verts[a] + verts[b]
            verts.append(m / np.linalg.norm(m))
            midpoint[key] = len(verts) - 1
        return midpoint[key]

    return [
        tri
        for a, b, c in faces
        for tri in ((a, mid(a, b), mid(c, a)), (b, mid(b, c), mid(a, b)),
                    (c, mid(c, a), mid(b, c)), (mid(a, b), mid(b, c), mid(c, a)))
    ]  # fmt: skip


def torus(major: float, minor: float, segments: int, rings: int) -> tuple[np.ndarray, np.ndarray]:
    """A torus around +y, outward winding; 2 * segments * rings triangles."""
    u = np.linspace(0, 2 * np.pi, segments, endpoint=False)
    w = np.linspace(0, 2 * np.pi, rings, endpoint=False)
    uu, ww = np.meshgrid(u, w, indexing="ij")
    r = major + minor * np.cos(ww)
    verts = np.stack([r * np.cos(uu), minor * np.sin(ww), r * np.sin(uu)], -1).reshape(-1, 3)
    faces = []
    for i in range(segments):
        for j in range(rings):
            a, b = i * rings + j, ((i + 1) % segments) * rings + j
            c, d = ((i + 1) % segments) * rings + (j + 1) % rings, i * rings + (j + 1) % rings
            faces += [(a, d, c), (a, c, b)]
    return verts, np.array(faces, np.int32)


def _grid_faces(n: int, checker_flip: bool = False) -> np.ndarray:
    """Two triangles per cell of an (n+1) x (n+1) vertex grid, in row order; with
    `checker_flip` the first triangle of every other cell is wound backwards."""
    faces = []
    for i in range(n):
        for j in range(n):
            a, b = i * (n + 1) + j, (i + 1) * (n + 1) + j
            c, d = b + 1, a + 1
            first, second = (a, d, c), (a, c, b)
            if checker_flip and (i + j) % 2:
                first = first[::-1]
            faces += [first, second]
    return np.array(faces, np.int32)


def height_field(
    n: int, size: float, amplitude: float, seed: int = 0
) -> tuple[np.ndarray, np.ndarray]:
    """A bumpy (n x n quads) terrain around y = 0 facing +y; 2 n^2 triangles."""
    rng = np.random.default_rng(seed)
    xs = np.linspace(-size / 2, size / 2, n + 1)
    x, z = np.meshgrid(xs, xs, indexing="ij")
    phases = rng.uniform(0, 2 * np.pi, 3)
    y = amplitude * (
        np.sin(2.1 * x + phases[0]) * np.cos(1.7 * z + phases[1])
        + 0.5 * np.sin(3.3 * (x + z) + phases[2])
    )
    verts = np.stack([x, y, z], -1).reshape(-1, 3)
    return verts, _grid_faces(n)


def mixed_winding(n: int, size: float) -> tuple[np.ndarray, np.ndarray]:
    """A flat grid facing -z where every other triangle is wound the other way."""
    xs = np.linspace(-size / 2, size / 2, n + 1)
    x, y = np.meshgrid(xs, xs, indexing="ij")
    verts = np.stack([x, y, np.zeros_like(x)], -1).reshape(-1, 3)
    return verts, _grid_faces(n, checker_flip=True)


def obj_text(vertices: np.ndarray, faces: np.ndarray) -> str:
    lines = [f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in vertices]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in faces]
    return "\n".join(lines) + "\n"


def ply_bytes(vertices: np.ndarray, faces: np.ndarray, byte_order: str = "<") -> bytes:
    """A binary PLY ('<' little- or '>' big-endian): float32 vertices, int32 triangles."""
    import io

    from plyfile import PlyData, PlyElement

    v = np.empty(len(vertices), dtype=[("x", "f4"), ("y", "f4"), ("z", "f4")])
    v["x"], v["y"], v["z"] = vertices.T
    f = np.empty(len(faces), dtype=[("vertex_indices", "i4", (3,))])
    f["vertex_indices"] = faces
    buf = io.BytesIO()
    PlyData(
        [PlyElement.describe(v, "vertex"), PlyElement.describe(f, "face")], byte_order=byte_order
    ).write(buf)
    return buf.getvalue()


def write_mesh(path: Path, vertices: np.ndarray, faces: np.ndarray) -> Path:
    """Write OBJ or binary little-endian PLY by suffix, atomically."""
    path = Path(path)
    data = (
        obj_text(vertices, faces).encode() if path.suffix == ".obj" else ply_bytes(vertices, faces)
    )
    return write_bytes_atomic(path, data)


def _moved(mesh: tuple[np.ndarray, np.ndarray], offset) -> tuple[np.ndarray, np.ndarray]:
    return mesh[0] + np.asarray(offset, float), mesh[1]


# The committed small meshes, relative to scenes/: path -> how to make it.
SCENE_MESHES = {
    "meshes/icosphere2.ply": lambda: icosphere(2),
    "meshes/torus.obj": lambda: torus(1.0, 0.35, 24, 12),
    "meshes/terrain.ply": lambda: height_field(16, 6.0, 0.25, seed=3),
    "meshes/mixed-winding.obj": lambda: mixed_winding(6, 2.4),
    "bench/meshes/icosphere3.ply": lambda: _moved(icosphere(3, 0.8), (-1.3, 0.8, 0.0)),
}


def write_scene_meshes(scenes: Path = SCENES_DIR) -> list[Path]:
    return [write_mesh(scenes / name, *make()) for name, make in SCENE_MESHES.items()]


if __name__ == "__main__":
    for p in write_scene_meshes():
        print(f"wrote {p}")
