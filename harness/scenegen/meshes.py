"""Meshes the generator places: made from a triangle budget, about unit size.

Each maker returns float64 (N, 3) vertices and int32 (M, 3) faces with at most
`triangles` faces, outward (counter-clockwise) winding, centred on the origin
within the unit ball, so the drawer only scales, turns and moves them. Faces
are built with numpy, so a million triangles take well under a second.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from harness.meshgen import icosphere

Mesh = tuple[np.ndarray, np.ndarray]


def _grid_faces(rows: int, cols: int, wrap_rows: bool, wrap_cols: bool) -> np.ndarray:
    """Two triangles per cell of a rows x cols vertex grid (indices row * cols + col)."""
    r = np.arange(rows if wrap_rows else rows - 1)
    c = np.arange(cols if wrap_cols else cols - 1)
    rr, cc = np.meshgrid(r, c, indexing="ij")
    a = rr * cols + cc
    b = ((rr + 1) % rows) * cols + cc
    d = rr * cols + (cc + 1) % cols
    e = ((rr + 1) % rows) * cols + (cc + 1) % cols
    faces = np.stack([np.stack([a, d, e], -1), np.stack([a, e, b], -1)], -2)
    return faces.reshape(-1, 3).astype(np.int32)


def sphere_mesh(triangles: int, rng: np.random.Generator) -> Mesh:
    """An icosphere, 20 * 4^k triangles, optionally made lumpy (still star-shaped)."""
    k = max(0, min(6, int(math.log(max(triangles, 20) / 20, 4))))
    v, f = icosphere(k)
    if rng.random() < 0.5:
        phase = rng.uniform(0, 2 * np.pi, 3)
        bumps = 1 + 0.15 * np.sin(3 * v[:, 0] + phase[0]) * np.sin(3 * v[:, 1] + phase[1])
        v = v * (bumps / (1 + 0.15))[:, None]
    return v, f


def torus_mesh(triangles: int, rng: np.random.Generator) -> Mesh:
    """A torus around +y (major 0.7, minor 0.3 of the unit ball); 2 * s * r triangles."""
    rings = max(4, int(math.sqrt(triangles / 4)))
    segments = max(6, triangles // (2 * rings))
    u = np.linspace(0, 2 * np.pi, segments, endpoint=False)
    w = np.linspace(0, 2 * np.pi, rings, endpoint=False)
    uu, ww = np.meshgrid(u, w, indexing="ij")
    minor = rng.uniform(0.2, 0.35)
    r = (1 - minor) + minor * np.cos(ww)
    v = np.stack([r * np.cos(uu), minor * np.sin(ww), r * np.sin(uu)], -1).reshape(-1, 3)
    # Grid order (segment, ring) with these offsets winds the faces outward.
    return v, _grid_faces(segments, rings, True, True)


def _sheet(n: int, rng: np.random.Generator, amplitude: float) -> np.ndarray:
    """Vertices of an (n+1)^2 wavy sheet over [-0.7, 0.7]^2 in x, z, facing +y."""
    xs = np.linspace(-0.7, 0.7, n + 1)
    x, z = np.meshgrid(xs, xs, indexing="ij")
    f = rng.uniform(2, 6, 2)
    p = rng.uniform(0, 2 * np.pi, 2)
    y = amplitude * np.sin(f[0] * x + p[0]) * np.cos(f[1] * z + p[1])
    return np.stack([x, y, z], -1).reshape(-1, 3)


def terrain_mesh(triangles: int, rng: np.random.Generator) -> Mesh:
    """A bumpy square patch facing +y; 2 n^2 triangles."""
    n = max(1, int(math.sqrt(triangles / 2)))
    faces = _grid_faces(n + 1, n + 1, False, False)
    return _sheet(n, rng, rng.uniform(0.05, 0.2)), faces


def mixed_winding_mesh(triangles: int, rng: np.random.Generator) -> Mesh:
    """A terrain patch whose every other triangle is wound the other way (one-sidedness)."""
    v, f = terrain_mesh(triangles, rng)
    f[1::2] = f[1::2, ::-1]
    return v, f


def fins_mesh(triangles: int, rng: np.random.Generator) -> Mesh:
    """Parallel wavy fins (a radiator): much surface in a small box, for large budgets.

    A mesh of T triangles each larger than 1e-6 of its box squared needs more
    surface than a face of its box; K stacked sheets hold K times as much.
    """
    count = max(2, min(16, triangles // 50_000 + 2))
    n = max(1, int(math.sqrt(triangles / (2 * count))))
    verts, faces = [], []
    for i in range(count):
        sheet = _sheet(n, rng, 0.5 / count)
        sheet[:, 1] += -0.7 + 1.4 * (i + 0.5) / count
        faces.append(_grid_faces(n + 1, n + 1, False, False) + len(verts) * len(sheet))
        verts.append(sheet)
    return np.concatenate(verts), np.concatenate(faces).astype(np.int32)


MESH_MAKERS: dict[str, Callable[[int, np.random.Generator], Mesh]] = {
    "sphere": sphere_mesh,
    "torus": torus_mesh,
    "terrain": terrain_mesh,
    "mixed-winding": mixed_winding_mesh,
    "fins": fins_mesh,
}


def min_triangle_area(vertices: np.ndarray, faces: np.ndarray) -> float:
    """The smallest triangle area of a mesh (0 for an empty one)."""
    if len(faces) == 0:
        return 0.0
    a, b, c = (vertices[faces[:, i]] for i in range(3))
    return float(0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1).min())


def ply_bytes(vertices: np.ndarray, faces: np.ndarray) -> bytes:
    """Binary little-endian PLY, float32 vertices and int32 triangles, built by numpy.

    The same bytes as `harness.meshgen.ply_bytes` (plyfile), which writes a face
    list row by row: a million triangles take it seconds, this a few milliseconds.
    """
    header = (
        "ply\nformat binary_little_endian 1.0\n"
        f"element vertex {len(vertices)}\n"
        "property float x\nproperty float y\nproperty float z\n"
        f"element face {len(faces)}\n"
        "property list uchar int vertex_indices\nend_header\n"
    )
    rows = np.empty(len(faces), dtype=[("n", "u1"), ("i", "<i4", (3,))])
    rows["n"], rows["i"] = 3, faces
    return header.encode() + np.asarray(vertices, "<f4").tobytes() + rows.tobytes()
