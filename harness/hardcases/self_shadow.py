"""Self-shadowing of scenes translated by 10^k: lit points must stay lit.

A convex surface cannot shadow a point of itself from a light in front of its
tangent plane there, so every such point is lit (by construction). Camera rays
come straight down the normal onto random points of a sphere mesh
(icosphere(2), checked strictly convex) or an analytic unit sphere, both moved
10^k from the origin; each point gets one light 1000 units away in a direction
whose cosine to the normal is log-uniform in [1e-4, 1]: mostly grazing. A spawned
shadow ray that starts below the surface, or whose fixed epsilon is smaller
than the hit point's error, reports a false shadow.
"""

from __future__ import annotations

import numpy as np

from harness.meshgen import icosphere
from tracer.scene import Mesh, Sphere

from . import exact
from .inputs import f32, grazing_directions, random_directions, rng, unit
from .measure import shadow_figures
from .record import SPAWN_MODES, CaseRecord, percent, power_label
from .scenes import MATTE

POINTS = 4000
# Camera rays start this far above the surface, along its normal.
CAMERA_HEIGHT = 0.5
# Lights sit this far from the point, so even the most grazing one (cosine
# 1e-4) is 0.1 units in front of the tangent plane: far beyond the float32
# rounding of its position (0.004 at 1e5).
LIGHT_DISTANCE = 1000.0
LOWEST_COSINE = 1e-4
# A point counts as lit when the light is this far in front of its tangent
# plane; the float64 error of that test at |L| ~ 1e5 is ~1e-8.
LIT_MARGIN = 1e-2
# Barycentric distance of mesh points from their triangle's edges, so that
# the float32 camera ray still lands on the intended (sampled) triangle.
EDGE_MARGIN = 0.15
MESH_SUBDIVISIONS = 2
# Direction of the translation (unit): the centre lands at 10^k * this.
DIRECTION = np.array([0.6, 0.8, 0.0])

_TRUTH = (
    "by construction: a point of a convex surface is lit by a light in front of its "
    "tangent plane (convexity checked; light at least 0.01 in front)"
)


def _convex(vertices: np.ndarray, faces: np.ndarray) -> bool:
    """True when every vertex lies strictly behind every face it is not on."""
    a, b, c = (vertices[faces[:, i]] for i in range(3))
    n = np.cross(b - a, c - a)
    height = np.einsum("fk,fvk->fv", n, vertices[None] - a[:, None])
    height[np.arange(len(faces))[:, None], faces] = -np.inf
    return bool(height.max() < 0)


def _mesh_points(gen, vertices, faces, n: int):
    """Random points inside random faces: the points, the faces' unit normals, the faces."""
    which = gen.integers(len(faces), size=n)
    bary = EDGE_MARGIN + (1 - 3 * EDGE_MARGIN) * gen.dirichlet(np.ones(3), size=n)
    a, b, c = (vertices[faces[which, i]] for i in range(3))
    normal = np.cross(b - a, c - a)
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    return bary[:, :1] * a + bary[:, 1:2] * b + bary[:, 2:] * c, normal, a


def _lit_record(name, setup, objects, o, d, lights, lit, mitsuba) -> CaseRecord:
    o, d, lights = o[lit], d[lit], lights[lit]

    def score(verdict):
        return percent(int((verdict != 0).sum()), len(verdict))

    figures = shadow_figures(objects, o, d, lights, score, SPAWN_MODES, mitsuba)
    return CaseRecord(
        name,
        setup,
        _TRUTH,
        "lit points reported shadowed (or missed)",
        "% of lit points",
        figures,
        samples=int(lit.sum()),
        excluded=int((~lit).sum()),
    )


def mesh_self_shadow(offset: float, mitsuba: bool = True) -> CaseRecord:
    """Lit points of a float32 sphere mesh (icosphere(2), radius 1) moved `offset` away."""
    gen = rng(20)
    base, faces = icosphere(MESH_SUBDIVISIONS)
    vertices = f32(base + offset * DIRECTION)
    if not _convex(vertices, faces):
        raise AssertionError(f"icosphere({MESH_SUBDIVISIONS}) at {offset:g} is not convex")
    p, n, a = _mesh_points(gen, vertices, faces, POINTS)
    o, d = f32(p + CAMERA_HEIGHT * n), f32(-n)
    w, _ = grazing_directions(gen, n, LOWEST_COSINE)
    lights = f32(p + LIGHT_DISTANCE * w)
    lit = np.einsum("ij,ij->i", n, lights - a) > LIT_MARGIN
    mesh = Mesh(None, vertices, faces.astype(np.int32), MATTE)
    setup = (
        f"icosphere({MESH_SUBDIVISIONS}) of radius 1 ({len(faces)} triangles) moved "
        f"{offset:g} from the origin, {POINTS} points, lights mostly grazing"
    )
    return _lit_record(
        f"self-shadow-mesh-at-{power_label(offset)}", setup, [mesh], o, d, lights, lit, mitsuba
    )


def sphere_self_shadow(offset: float, mitsuba: bool = True) -> CaseRecord:
    """Lit points of an analytic unit sphere moved `offset` away."""
    gen = rng(21)
    centre = f32(offset * DIRECTION)
    n = random_directions(gen, POINTS)
    p = centre + n
    o, d = f32(p + CAMERA_HEIGHT * n), f32(-n)
    # The light is placed from the exact hit of the float32 ray, which the
    # rounding of o moves by up to ulp(offset) from p.
    t = np.array([h.t for h in exact.sphere_hits(o, d, centre, 1.0)])
    hit = o + t[:, None] * d
    w, _ = grazing_directions(gen, unit(hit - centre), LOWEST_COSINE)
    lights = f32(hit + LIGHT_DISTANCE * w)
    lit = np.einsum("ij,ij->i", hit - centre, lights - hit) > LIT_MARGIN
    setup = (
        f"analytic unit sphere moved {offset:g} from the origin, {POINTS} points, "
        "lights mostly grazing"
    )
    return _lit_record(
        f"self-shadow-sphere-at-{power_label(offset)}",
        setup,
        [Sphere(tuple(centre), 1.0, MATTE)],
        o,
        d,
        lights,
        lit,
        mitsuba,
    )
