"""The BVH finds exactly the hits of a brute-force search, and a closed mesh is watertight."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import tracer
from harness import meshgen
from tracer import _core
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


BOX_TEST_DIGEST = """
import hashlib, sys
import numpy as np
import tracer
from tracer import _core
r = tracer.render(tracer.load_scene(sys.argv[1]), spp=4, threads=2)
h = hashlib.sha256()
for a in (r.image, r.object, r.kinds, r.shadowed, r.reflected):
    h.update(np.ascontiguousarray(a).tobytes())
print(_core.box_test(), h.hexdigest(), r.rays)
"""


def _box_test_digest(scene: Path, no_avx: bool) -> list[str]:
    env = {k: v for k, v in os.environ.items() if k != "TRACER_NO_AVX"}
    if no_avx:
        env["TRACER_NO_AVX"] = "1"
    out = subprocess.run(
        [sys.executable, "-c", BOX_TEST_DIGEST, str(scene)],
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    return out.stdout.split()


def test_avx_and_sse2_box_tests_render_the_same_bytes():
    # Camera and shadow rays through a mesh's BVH.
    scene = Path(__file__).parents[2] / "scenes" / "mesh-icosphere.toml"
    if _core.box_test() != "avx":
        pytest.skip("this CPU has no AVX: there is only one box test to run")
    avx, sse2 = _box_test_digest(scene, False), _box_test_digest(scene, True)
    assert (avx[0], sse2[0]) == ("avx", "sse2")
    assert avx[1:] == sse2[1:]
