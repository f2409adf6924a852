"""Two triangle cases: the shared diagonal of a quad, and degenerate triangles.

Shared diagonal: a planar quad split along its diagonal into two triangles
(two scene objects with the same vertex values); rays aimed exactly at points
of the diagonal must hit one of them. Degenerate triangles (collinear
vertices, a repeated vertex, all three equal) have no area: rays aimed exactly
at them must miss, with no NaN.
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
