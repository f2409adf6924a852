"""Rays from inside a closed sphere mesh, aimed at its vertices, its edges, or anywhere.

A ray from a point strictly inside a closed (watertight) triangle mesh must
hit it: by construction, no miss is allowed. Rays aimed exactly at a shared
vertex or edge are where a non-watertight test (Moller-Trumbore in float)
lets a ray slip between the triangles that share it.
"""

from __future__ import annotations

import numpy as np

from harness.meshgen import icosphere
from tracer.scene import Mesh

from .inputs import f32, random_directions, rng
from .measure import hit_figures
from .record import INTERSECT_MODES, CaseRecord, per_million
from .scenes import MATTE

SUBDIVISIONS = 4
RANDOM_RAYS = 20000
# Fractions along each edge the edge rays aim at: exact binary fractions, so
# the aimed-at point is exactly on the edge (float64 sums of float32 vertices).
EDGE_FRACTIONS = (0.25, 0.5, 0.75)
# Random origins lie within this fraction of the radius.
INSIDE = 0.5

_TRUTH = "by construction: every ray from strictly inside a closed mesh hits it"


def _mesh() -> Mesh:
    v, f = icosphere(SUBDIVISIONS)
    return Mesh(None, f32(v), f.astype(np.int32), MATTE)


def _edges(faces: np.ndarray) -> np.ndarray:
    pairs = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    return np.unique(np.sort(pairs, axis=1), axis=0)


def _record(kind: str, setup: str, mesh: Mesh, o, d, mitsuba: bool) -> CaseRecord:
    def score(t, prim):
        return per_million(int((~np.isfinite(t) | (prim != 0)).sum()), len(t))

    figures = hit_figures([mesh], o, d, score, INTERSECT_MODES, mitsuba)
    return CaseRecord(
        f"closed-mesh-{kind}",
        setup,
        _TRUTH,
        "rays that miss",
        "per million rays",
        figures,
        samples=len(o),
    )


def at_vertices(mitsuba: bool = True) -> CaseRecord:
    """From the centre, one ray through each vertex exactly (direction = the vertex)."""
    mesh = _mesh()
    d = mesh.vertices
    setup = (
        f"icosphere({SUBDIVISIONS}) of radius 1, float32 vertices, one ray from the centre "
        f"through each of its {len(d)} vertices"
    )
    return _record("vertices", setup, mesh, np.zeros_like(d), d, mitsuba)


def at_edges(mitsuba: bool = True) -> CaseRecord:
    """From the centre, rays through points at 1/4, 1/2, 3/4 of every edge."""
    mesh = _mesh()
    e = _edges(mesh.faces)
    a, b = mesh.vertices[e[:, 0]], mesh.vertices[e[:, 1]]
    d = np.concatenate([(1 - s) * a + s * b for s in EDGE_FRACTIONS])
    setup = (
        f"icosphere({SUBDIVISIONS}) of radius 1, rays from the centre through 1/4, 1/2 "
        f"and 3/4 of each of its {len(e)} edges (exact in float64; Mitsuba rounds to "
        "float32)"
    )
    return _record("edges", setup, mesh, np.zeros_like(d), d, mitsuba)


def random_rays(mitsuba: bool = True) -> CaseRecord:
    """Random origins inside half the radius, random directions."""
    gen = rng(30)
    mesh = _mesh()
    o = f32(random_directions(gen, RANDOM_RAYS) * INSIDE * gen.uniform(size=(RANDOM_RAYS, 1)))
    d = f32(random_directions(gen, RANDOM_RAYS))
    setup = (
        f"icosphere({SUBDIVISIONS}) of radius 1, {RANDOM_RAYS} random rays from random "
        f"points within {INSIDE} of the centre"
    )
    return _record("random", setup, mesh, o, d, mitsuba)
