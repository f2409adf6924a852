"""A BVH node that SAH cannot split still holds every triangle past a leaf's limit.

A leaf stores its triangle count in 16 bits; when binned SAH finds no split (here:
65,536 triangles whose bounding boxes are one box, so every centroid coincides) a
node of more than 0xffff triangles must be split in the middle, not become a leaf
whose count wraps to 0.
"""

from __future__ import annotations

import numpy as np

import tracer

SIDE = 256  # SIDE * SIDE = 65,536 triangles: one more than a leaf can count
HALF = 1000.0  # every triangle's bounding box is [-HALF, HALF]^2 in z = 0


def _write_ply(path, vertices: np.ndarray, faces: np.ndarray) -> None:
    header = (
        "ply\nformat binary_little_endian 1.0\n"
        f"element vertex {len(vertices)}\nproperty float x\nproperty float y\nproperty float z\n"
        f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n"
    )
    rows = np.empty(len(faces), dtype=[("n", "u1"), ("v", "<i4", 3)])
    rows["n"], rows["v"] = 3, faces
    path.write_bytes(header.encode() + vertices.astype("<f4").tobytes() + rows.tobytes())


def _triangles() -> np.ndarray:
    """(-H, -H), (H, y), (x, H): x, y over a grid; each box is the square, each faces +z."""
    step = 2 * HALF / SIDE
    x, y = np.meshgrid(HALF - step * np.arange(SIDE), -HALF + step * np.arange(SIDE))
    n = x.size
    v0 = np.tile([-HALF, -HALF, 0.0], (n, 1))
    v1 = np.stack([np.full(n, HALF), y.ravel(), np.zeros(n)], axis=1)
    v2 = np.stack([x.ravel(), np.full(n, HALF), np.zeros(n)], axis=1)
    return np.stack([v0, v1, v2], axis=1)


def test_every_triangle_of_an_unsplittable_node_is_kept(tmp_path):
    triangles = _triangles()
    count = len(triangles)
    _write_ply(tmp_path / "box.ply", triangles.reshape(-1, 3), np.arange(3 * count).reshape(-1, 3))
    scene = tracer.load_dict(
        {
            "scene": {"title": "box", "features": ["mesh", "point-light"]},
            "camera": {"position": [0, 0, 5e3], "look_at": [0, 0, 0], "fov": 60, "width": 8,
                       "height": 8},
            "materials": {"m": {"color": [1, 1, 1]}},
            "lights": [{"position": [0, 0, 4e3], "intensity": 1.0}],
            "objects": [{"type": "mesh", "file": "box.ply", "material": "m"}],
        },
        path=tmp_path / "box.toml",
    )  # fmt: skip
    # Points with x + y < 0 lie in the triangle (-H, -H), (H, -H), (-H, H) at least.
    rng = np.random.default_rng(7)
    p = rng.uniform(-HALF, HALF, (256, 2))
    p = p[p.sum(axis=1) < -1.0]
    origins = np.column_stack([p, np.full(len(p), 10.0)])
    hits = tracer.intersect(scene, origins, np.tile([0.0, 0.0, -1.0], (len(p), 1)))
    missed = np.flatnonzero(hits.prim < 0)
    assert missed.size == 0, f"{missed.size} of {len(p)} rays missed, first at {p[missed[:3]]}"
    assert np.allclose(hits.t, 10.0)
