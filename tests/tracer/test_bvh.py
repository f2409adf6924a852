"""The BVH finds exactly the hits of a brute-force search, and a closed mesh is watertight."""

import numpy as np

import tracer
from harness import meshgen
from tracer.scene import KIND_CODE, Mesh

from .conftest import scene_from


def with_mesh(vertices, faces):
    import dataclasses

    scene = scene_from(
        """
        [materials.m]
        color = [0.5, 0.5, 0.5]
        [[lights]]
        position = [0, 5, -5]
        intensity = 10
        [[objects]]
        type = "sphere"
        center = [0, 0, 100]
        radius = 0.001
        material = "m"
        """
    )
    mesh = Mesh(scene.path, np.asarray(vertices, float), np.asarray(faces, np.int32), "m")
    return dataclasses.replace(scene, objects=(mesh,))


def brute_force(vertices, faces, o, d):
    """Nearest hit t of each ray over every triangle, float64 Moller-Trumbore in numpy."""
    v0, v1, v2 = (vertices[faces[:, k]] for k in range(3))
    e1, e2 = v1 - v0, v2 - v0
    best = np.full(len(o), np.inf)
    for i in range(len(o)):
        p = np.cross(d[i], e2)
        det = np.einsum("ij,ij->i", e1, p)
        s = o[i] - v0
        with np.errstate(divide="ignore", invalid="ignore"):
            u = np.einsum("ij,ij->i", s, p) / det
            q = np.cross(s, e1)
            v = (q @ d[i]) / det
            t = np.einsum("ij,ij->i", e2, q) / det
        ok = (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 0)
        if ok.any():
            best[i] = t[ok].min()
    return best


def test_bvh_matches_brute_force_on_a_torus():
    v, f = meshgen.torus(1.0, 0.35, 24, 12)
    scene = with_mesh(v, f)
    rng = np.random.default_rng(7)
    o = rng.uniform(-3, 3, (400, 3))
    d = rng.normal(size=(400, 3))
    hits = tracer.intersect(scene, o, d)
    expected = brute_force(v, f, o, d)
    assert ((hits.prim == 0) == np.isfinite(expected)).all()
    finite = np.isfinite(expected)
    np.testing.assert_allclose(hits.t[finite], expected[finite], rtol=1e-9)
    assert (hits.kind[finite] == KIND_CODE["mesh"]).all()


def test_rays_from_inside_at_vertices_and_edges_never_escape():
    v, f = meshgen.icosphere(3)
    scene = with_mesh(v, f)
    edges = np.unique(
        np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), 1), axis=0
    )
    targets = np.concatenate([v, (v[edges[:, 0]] + v[edges[:, 1]]) / 2])
    origins = np.zeros_like(targets) + [0.01, -0.02, 0.015]
    hits = tracer.intersect(scene, origins, targets - origins)
    assert (hits.prim == 0).all(), f"{(hits.prim < 0).sum()} of {len(targets)} rays escaped"
