"""Triangle cases: the shared diagonal of a quad, exact edges of integer grids, and
degenerate triangles.

Shared diagonal: a planar quad split along its diagonal into two triangles
(two scene objects with the same vertex values); rays aimed exactly at points
of the diagonal must hit one of them. Degenerate triangles (collinear
vertices, a repeated vertex, all three equal) have no area: rays aimed exactly
at them must miss, with no NaN. Exact edges: rays whose edge function is
exactly 0 must still be counted by the triangles sharing the edge.
"""

from __future__ import annotations

import numpy as np

from tracer.scene import Mesh, Triangle

from .inputs import f32, hemisphere_directions, random_directions, rng, unit
from .measure import hit_figures
from .record import INTERSECT_MODES, CaseRecord
from .scenes import MATTE

# A parallelogram (so exactly planar) with dyadic vertices, tilted in space:
# points s * C on the diagonal A-C with s = k / 1024 are exact in float32.
A, B, C = (0.0, 0.0, 0.0), (1.5, 0.25, 0.5), (1.25, 1.5, 0.75)
D = tuple(np.add(A, np.subtract(C, B)).tolist())
DIAGONAL_STEPS = 1024
DIRECTIONS_PER_POINT = 4
# Smallest cosine between a diagonal ray and the quad's normal.
MIN_COS = 0.05
DEGENERATE_RAYS = 3000


def shared_diagonal(mitsuba: bool = True) -> CaseRecord:
    """Rays through exact points of a quad's diagonal, from random directions above it."""
    gen = rng(40)
    s = np.repeat(np.arange(1, DIAGONAL_STEPS) / DIAGONAL_STEPS, DIRECTIONS_PER_POINT)
    target = s[:, None] * np.asarray(C)
    normal = unit(np.cross(np.subtract(B, A), np.subtract(C, A))[None])
    w, _ = hemisphere_directions(gen, np.repeat(normal, len(s), axis=0), MIN_COS)
    d = f32(-w)
    o = target - d  # exact in float64: one unit back along the ray
    objects = [Triangle((A, B, C), MATTE), Triangle((A, C, D), MATTE)]

    def score(t, prim):
        return float((~np.isfinite(t) | (prim < 0)).sum())

    figures = hit_figures(objects, o, d, score, INTERSECT_MODES, mitsuba)
    return CaseRecord(
        "quad-shared-diagonal",
        f"tilted parallelogram as two triangles sharing the diagonal A-C, {len(s)} rays from "
        "random directions above it through exact points k/1024 of the diagonal",
        "by construction: each ray passes through the closed quad (float32 rounding of the "
        "origin moves it < 1e-6 along the quad, inside it)",
        "rays that miss",
        f"rays of {len(s)}",
        figures,
        samples=len(s),
    )


def _degenerate_mesh() -> Mesh:
    v = np.array([
        [0.0, 0.0, 0.0], [1.0, 0.5, 0.25], [0.5, 0.25, 0.125],  # collinear, v2 the midpoint
        [2.0, 0.0, 0.0], [2.5, 1.0, 0.5],                        # repeated vertex
        [-1.0, 0.5, 0.25],                                       # a single point
    ])  # fmt: skip
    f = np.array([[0, 1, 2], [3, 3, 4], [5, 5, 5]], dtype=np.int32)
    return Mesh(None, v, f, MATTE)


def degenerate_triangles(mitsuba: bool = True) -> CaseRecord:
    """Rays through exact points of zero-area triangles, from random directions."""
    gen = rng(41)
    mesh = _degenerate_mesh()
    v = mesh.vertices
    n = DEGENERATE_RAYS // 3
    s = gen.integers(0, 1024, size=(n, 1)) / 1024  # exact fractions
    targets = np.concatenate(
        [v[0] + s * (v[1] - v[0]), v[3] + s * (v[4] - v[3]), np.repeat(v[5:6], n, axis=0)]
    )
    d = f32(random_directions(gen, len(targets)))
    o = targets - d

    def score(t, prim):
        return float((np.isfinite(t) | np.isnan(t) | (prim >= 0)).sum())

    figures = hit_figures([mesh], o, d, score, INTERSECT_MODES, mitsuba)
    return CaseRecord(
        "degenerate-triangles",
        f"a mesh of three zero-area triangles (collinear, repeated vertex, one point), "
        f"{len(targets)} rays from random directions through exact points of them",
        "by construction: a zero-area triangle is hit by no ray",
        "false hits or NaN t",
        f"rays of {len(targets)}",
        figures,
        samples=len(targets),
    )


# Exact edges: a GRID x GRID grid of unit squares with integer vertices, split
# along alternating diagonals, in each of the three coordinate planes. Rays come
# along the plane's normal and at dyadic tilts (`EXACT_TILTS`, in the plane's own
# axes), through dyadic points of interior edges and through interior vertices,
# so every product of the watertight test is exact and the edge function of the
# edge aimed at is exactly 0: the triangles sharing it must still count the ray.
# Each plane holds 9 copies of the grid side by side, one per rotation of the
# vertex lists of the squares' first and second triangles, so that every shared
# edge is, in some copy, the same edge function (v0 -> v1) of both its triangles.
GRID = 4
EDGE_POINTS = (0.25, 0.5, 0.75)
EXACT_TILTS = ((0.0, 0.0), (0.25, 0.125), (-0.5, 0.25), (0.125, -0.5))
# Each plane's grid axes (u, v), its normal axis, and where it sits along the
# normal: far enough apart that no ray reaches another plane's grids.
PLANES = (((0, 1), 2, 0.0), ((1, 2), 0, -100.0), ((2, 0), 1, -100.0))
ROTATIONS = tuple((r1, r2) for r1 in range(3) for r2 in range(3))
# Copies of the grid lie this far apart along u: a tilted ray drifts <= 0.5.
COPY_STEP = 2 * GRID


def _grid() -> tuple[np.ndarray, np.ndarray]:
    """Vertices (u, v) and faces of the grid, counter-clockwise, diagonals alternating;
    faces 2k and 2k + 1 are the first and second triangles of square k."""
    n = GRID + 1
    uv = np.array([(i, j) for j in range(n) for i in range(n)], float)
    faces = []
    for j in range(GRID):
        for i in range(GRID):
            a, b, c, d = j * n + i, j * n + i + 1, (j + 1) * n + i + 1, (j + 1) * n + i
            faces += [[a, b, c], [a, c, d]] if (i + j) % 2 == 0 else [[a, b, d], [b, c, d]]
    return uv, np.array(faces, np.int32)


def _rotated(faces: np.ndarray, r1: int, r2: int) -> np.ndarray:
    """The first triangles' vertex lists rotated by r1, the second ones' by r2."""
    out = faces.copy()
    out[0::2] = np.roll(faces[0::2], -r1, axis=1)
    out[1::2] = np.roll(faces[1::2], -r2, axis=1)
    return out


def _interior_targets(uv: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Dyadic points of every edge off the grid's border, and every interior vertex."""
    pairs = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    edges = np.unique(np.sort(pairs, axis=1), axis=0)
    a, b = uv[edges[:, 0]], uv[edges[:, 1]]
    on_border = ((a == b) & ((a == 0) | (a == GRID))).any(axis=1)
    a, b = a[~on_border], b[~on_border]
    points = [(1 - s) * a + s * b for s in EDGE_POINTS]
    inner = uv[((uv > 0) & (uv < GRID)).all(axis=1)]
    return np.concatenate([*points, inner])


def _in_plane(uv: np.ndarray, plane, normal: float) -> np.ndarray:
    """Points (u, v) of a plane of `PLANES` in 3D, `normal` along its normal axis."""
    (ku, kv), kn, _ = plane
    out = np.zeros((len(uv), 3))
    out[:, ku], out[:, kv], out[:, kn] = uv[:, 0], uv[:, 1], normal
    return out


def _exact_edge_rays() -> tuple[Mesh, np.ndarray, np.ndarray]:
    uv, faces = _grid()
    targets = _interior_targets(uv, faces)
    vertices, all_faces, o, d = [], [], [], []
    for plane in PLANES:
        level = plane[2]
        for k, (r1, r2) in enumerate(ROTATIONS):
            shift = np.array([COPY_STEP * k, 0.0])
            all_faces.append(_rotated(faces, r1, r2) + len(uv) * len(vertices))
            vertices.append(_in_plane(uv + shift, plane, level))
            for tilt in EXACT_TILTS:
                step = _in_plane(np.array([tilt]), plane, -1.0)
                o.append(_in_plane(targets + shift, plane, level) - step)  # exact: dyadic
                d.append(np.repeat(step, len(targets), axis=0))
    mesh = Mesh(None, np.concatenate(vertices), np.concatenate(all_faces), MATTE)
    return mesh, np.concatenate(o), np.concatenate(d)


def exact_edges(mitsuba: bool = True) -> CaseRecord:
    """Rays through exact points of interior edges and vertices of integer-vertex grids."""
    mesh, o, d = _exact_edge_rays()

    def score(t, prim):
        return float((~np.isfinite(t) | (prim < 0)).sum())

    figures = hit_figures([mesh], o, d, score, INTERSECT_MODES, mitsuba)
    return CaseRecord(
        "triangle-grid-exact-edges",
        f"{GRID}x{GRID} grids of unit squares split along alternating diagonals, integer "
        f"vertices, {len(ROTATIONS)} vertex orders each in the planes z = 0, x = -100, "
        f"y = -100; {len(o)} rays along each normal and at dyadic tilts through k/4 points "
        "of interior edges and through interior vertices",
        "by construction: each ray crosses the closed grid away from its border (all "
        "arithmetic exact, edge functions exactly 0 on the edge aimed at)",
        "rays that miss",
        f"rays of {len(o)}",
        figures,
        samples=len(o),
    )
