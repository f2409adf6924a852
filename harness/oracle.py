"""A brute-force float64 oracle of the model: a third opinion beside the tracer and Mitsuba.

Written from the model's text alone (docs/scene-format.md, "The model"), in
vectorized numpy, importing nothing from `tracer._core`: the Python scene model
(`tracer.scene`) only tells it what the scene contains.

Brute force
-----------
Every ray is tested against every surface of the scene: no acceleration
structure, no grid, no skipped shadow test, no special case for a scene's
shape. A ray block of n rays against C surfaces fills an (n, C) matrix of
distances; the nearest hit is its row-wise `argmin`, whose first minimum is
the lowest column. Columns follow the scene's primitive order (a mesh's
triangles in file order; a capped cylinder's side, then its cap at p0, then at
p1), so at equal t the lowest primitive index wins, as the model says. The
cost is n x C per bounce and light, hence `MAX_TRIANGLES`: scenes beyond it
are out of the oracle's scope (`in_scope`) and the caller skips and counts them.

Numerics, and why no epsilon is needed
--------------------------------------
Everything is float64. Spheres and cylinders solve a t^2 + 2 b t + c = 0 with
the stable pair of roots q / a and c / q, q = -(b + sign(b) sqrt(disc)), and the
discriminant from the ray's closest approach, disc = a (r^2 - |f - (b / a) d|^2)
(f the origin relative to the centre or axis), which does not cancel when the
ray passes far from the centre. Triangles use three edge functions (Pluecker
products of the ray with each edge), vertices and ray origins taken relative to
the eye, so the magnitudes are distances within the view, never coordinates
10^4 from the origin; a shared edge is built from the same numbers negated for
its two triangles, so a ray can slip between them only within the rounding of
a six-term sum of the edge (about 1e-16 of the view's size).

A spawned ray (shadow or mirror) carries the surface it leaves, and that one
surface is intersected without its root at t = 0: a flat surface (plane,
triangle, cap disc) cannot be met again by a ray leaving it, so it is skipped;
a quadric's other intersection is the nonzero root of a t^2 + 2 b t = 0,
t = -2 b / a, taken when positive (a ray leaving a sphere's or cylinder's
inside towards its far wall). Every other surface counts from t > 0. So there
is no offset at all: an occluder at distance s from the surface shadows for
any s above the rounding of the hit point (|p| 2^-53, 1e-12 at 10^4 units),
where Mitsuba's float32 offset (1 + |p|) 1500 2^-24 is 1.5 units there and the
tracer's 1e-9 max(1, |p|) is 1e-5. Shadow rays run from the hit point x to
the light with direction (light - x) and count hits with 0 < t < 1, the open
segment; only a light lying exactly on a surface is ambiguous, and the cosine
is 0 there anyway.

Camera and pixels
-----------------
A pinhole at `position`, forward f = unit(look_at - position), left =
unit(up x f), up' = f x left: the format's rule (docs/scene-format.md, "The
camera") that with the camera at (0, 0, -5) looking at the origin, up +y, world
+x lands in the left half and +y in the top half. The film point (fx, fy), in
pixels from the top-left corner, looks
along f + left (1 - 2 fx / W) tan(fov / 2) + up' (1 - 2 fy / H) tan(fov / 2) H / W:
row 0 is the top, `fov` spans the width, pixels are square. Rendered at another
size, the fov across the width stays, so another aspect ratio shows more or less
of the scene above and below (the tracer does the same on a resized camera).
A pixel is the mean of n x n stratified samples, each jittered uniformly in its
stratum by the oracle's own seeded generator (the estimator of the model, not
the tracer's random numbers). No near or far clipping.

Examples
--------
>>> import tracer
>>> scene = tracer.load_scene("scenes/sphere-one-light.toml")  # doctest: +SKIP
>>> render_oracle(scene, 64, 48, spp=16).shape  # doctest: +SKIP
(48, 64, 3)
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass

import numpy as np

from tracer.scene import (
    FiniteCylinder,
    InfiniteCylinder,
    Mesh,
    Plane,
    RenderSettings,
    Scene,
    Sphere,
    Triangle,
)

# Brute force costs rays x triangles per pass: 10k triangles against a 64x48 16-spp
# image is 5e8 ray-triangle tests per pass, about a minute of numpy; beyond it the
# oracle declines the scene (`in_scope`) and the caller counts it as skipped.
MAX_TRIANGLES = 10_000
# Camera rays traced together: bounds the per-ray state (a few MiB) of one block.
RAY_BLOCK = 65_536
# Ray x surface pairs in one distance matrix: each float64 temporary is 256 KiB (cache
# sized), and the triangle test's (n, 6) x (6, M) products stay under OpenBLAS's
# single-thread threshold (m n k <= 262144), since threaded small products stall for
# milliseconds on a busy machine (measured: 4 s against 26 s for mesh-torus at 2^18).
PAIR_BLOCK = 1 << 15

_AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}
# Internal surface kinds: a finite cylinder is one tube and up to two discs.
_SPHERE, _PLANE, _TUBE, _DISC, _TRIANGLE = range(5)
_KINDS = (_SPHERE, _PLANE, _TUBE, _DISC, _TRIANGLE)


def triangle_count(scene: Scene) -> int:
    """Triangles in `scene`: lone triangles plus every mesh's faces."""
    return sum(
        len(o.faces) if isinstance(o, Mesh) else isinstance(o, Triangle) for o in scene.objects
    )


def in_scope(scene: Scene) -> bool:
    """Whether the oracle renders `scene`: at most `MAX_TRIANGLES` triangles."""
    return triangle_count(scene) <= MAX_TRIANGLES


# --- The scene as columns of surfaces -------------------------------------------------


@dataclass(frozen=True, eq=False)
class _World:
    """Surfaces by kind (params rows and their column), and per-column material index."""

    params: dict[int, np.ndarray]  # kind -> (M, k) float64 rows
    prepared: dict[int, object]  # kind -> what its distance function takes
    columns: dict[int, np.ndarray]  # kind -> (M,) column of each row
    places: dict[int, slice | np.ndarray]  # kind -> its columns, a slice where contiguous
    kind_of: np.ndarray  # (C,) internal kind of each column
    row_of: np.ndarray  # (C,) row in its kind's params
    material_of: np.ndarray  # (C,) index into the material arrays
    color: np.ndarray  # (K, 3) diffuse albedo
    k: np.ndarray  # (K,) reflectivity
    mirror: np.ndarray  # (K, 3) mirror tint
    two_sided: np.ndarray  # (K,) bool
    light_pos: np.ndarray  # (L, 3)
    light_power: np.ndarray  # (L, 3) intensity * colour

    @property
    def size(self) -> int:
        return len(self.kind_of)


def _unit(v) -> np.ndarray:
    v = np.asarray(v, np.float64)
    return v / np.linalg.norm(v)


def _object_surfaces(obj) -> list[tuple[int, list[float]]]:
    """The (kind, params) rows of one scene object, in column order."""
    if isinstance(obj, Sphere):
        return [(_SPHERE, [*obj.center, obj.radius])]
    if isinstance(obj, Plane):
        length = float(np.linalg.norm(obj.normal))
        return [(_PLANE, [*(np.asarray(obj.normal) / length), obj.d / length])]
    if isinstance(obj, InfiniteCylinder):
        return [(_TUBE, [*obj.center, *_AXES[obj.axis], obj.radius, -math.inf, math.inf])]
    if isinstance(obj, FiniteCylinder):
        p0, p1 = np.asarray(obj.p0, np.float64), np.asarray(obj.p1, np.float64)
        height = float(np.linalg.norm(p1 - p0))
        u = (p1 - p0) / height
        rows = [(_TUBE, [*p0, *u, obj.radius, 0.0, height])]
        if obj.caps:
            rows += [(_DISC, [*p0, *(-u), obj.radius]), (_DISC, [*p1, *u, obj.radius])]
        return rows
    if isinstance(obj, Triangle):
        return [(_TRIANGLE, list(np.ravel(obj.vertices)))]
    if isinstance(obj, Mesh):
        corners = np.asarray(obj.vertices, np.float64)[np.asarray(obj.faces)]
        return [(_TRIANGLE, list(row)) for row in corners.reshape(-1, 9)]
    raise TypeError(f"unknown object {type(obj).__name__}")


def _place(cols: np.ndarray) -> slice | np.ndarray:
    """A slice for a contiguous run of columns (cheaper to fill), else the indices."""
    if np.array_equal(cols, np.arange(cols[0], cols[0] + len(cols))):
        return slice(int(cols[0]), int(cols[0]) + len(cols))
    return cols


def _build_world(scene: Scene) -> _World:
    names = sorted(scene.materials)
    index = {name: i for i, name in enumerate(names)}
    rows: dict[int, list] = {kind: [] for kind in _KINDS}
    cols: dict[int, list] = {kind: [] for kind in _KINDS}
    kind_of, row_of, material_of = [], [], []
    for obj in scene.objects:
        for kind, params in _object_surfaces(obj):
            cols[kind].append(len(kind_of))
            kind_of.append(kind)
            row_of.append(len(rows[kind]))
            material_of.append(index[obj.material])
            rows[kind].append(params)
    mats = [scene.materials[n] for n in names]
    params = {k: np.asarray(r, np.float64) for k, r in rows.items() if r}
    columns = {k: np.asarray(c, np.int64) for k, c in cols.items() if c}
    prepared: dict[int, object] = dict(params)
    if _TRIANGLE in params:
        eye = np.asarray(scene.camera.position, np.float64)
        prepared[_TRIANGLE] = _Triangles.of(params[_TRIANGLE], eye)
    return _World(
        params=params,
        prepared=prepared,
        columns=columns,
        places={k: _place(c) for k, c in columns.items()},
        kind_of=np.asarray(kind_of, np.int64),
        row_of=np.asarray(row_of, np.int64),
        material_of=np.asarray(material_of, np.int64),
        color=np.asarray([m.color for m in mats], np.float64),
        k=np.asarray([m.reflectivity for m in mats], np.float64),
        mirror=np.asarray([m.mirror_color for m in mats], np.float64),
        two_sided=np.asarray([m.two_sided for m in mats], bool),
        light_pos=np.asarray([li.position for li in scene.lights], np.float64).reshape(-1, 3),
        light_power=np.asarray(
            [np.multiply(li.color, li.intensity) for li in scene.lights], np.float64
        ).reshape(-1, 3),
    )


# --- Distances: (n rays) x (M surfaces of one kind) -----------------------------------
# Each returns t (n, M), +inf on a miss or t <= 0. `own` (n, M) marks the surface a
# ray leaves: flat ones are skipped there, quadrics keep only their nonzero root.


def _positive(t: np.ndarray) -> np.ndarray:
    return np.where(t > 0.0, t, np.inf)  # NaN (0/0 of a degenerate ray) is a miss too


def _quadric(a, b, f_perp_sq, r_sq, c, own):
    """Roots of a t^2 + 2 b t + c = 0, near first, and the own-surface root -2 b / a."""
    disc = a * (r_sq - f_perp_sq)
    root = np.sqrt(np.maximum(disc, 0.0))
    q = -(b + np.copysign(root, b))
    t0, t1 = q / a, c / q
    near, far = np.minimum(t0, t1), np.maximum(t0, t1)
    miss = disc < 0.0
    near = np.where(miss | own, np.nan, near)
    far = np.where(own, -2.0 * b / a, np.where(miss, np.nan, far))
    return near, far


def _sphere_t(o, d, p, own):
    f = o[:, None, :] - p[None, :, :3]  # (n, M, 3)
    a = np.einsum("ij,ij->i", d, d)[:, None]
    b = np.einsum("imj,ij->im", f, d)
    r_sq = p[None, :, 3] ** 2
    perp = f - (b / a)[:, :, None] * d[:, None, :]
    c = np.einsum("imj,imj->im", f, f) - r_sq
    near, far = _quadric(a, b, np.einsum("imj,imj->im", perp, perp), r_sq, c, own)
    return _positive(np.where(near > 0.0, near, far))


def _plane_t(o, d, p, own):
    n, off = p[:, :3], p[:, 3]
    t = -(o @ n.T + off[None, :]) / (d @ n.T)
    return np.where(own, np.inf, _positive(t))


def _tube_t(o, d, p, own):
    base, u, r, lo, hi = p[:, :3], p[:, 3:6], p[:, 6], p[:, 7], p[:, 8]
    f = o[:, None, :] - base[None, :, :]
    fu = np.einsum("imj,mj->im", f, u)
    du = d @ u.T
    fp = f - fu[:, :, None] * u[None, :, :]
    dp = d[:, None, :] - du[:, :, None] * u[None, :, :]
    a = np.einsum("imj,imj->im", dp, dp)
    b = np.einsum("imj,imj->im", fp, dp)
    r_sq = (r**2)[None, :]
    with np.errstate(divide="ignore", invalid="ignore"):  # a = 0: a ray along the axis
        perp = fp - (b / a)[:, :, None] * dp
        c = np.einsum("imj,imj->im", fp, fp) - r_sq
        near, far = _quadric(a, b, np.einsum("imj,imj->im", perp, perp), r_sq, c, own)

    def on_tube(t):
        s = fu + t * du
        return (t > 0.0) & (s >= lo[None, :]) & (s <= hi[None, :])

    return np.where(on_tube(near), near, np.where(on_tube(far), far, np.inf))


def _disc_t(o, d, p, own):
    centre, m, r = p[:, :3], p[:, 3:6], p[:, 6]
    f = centre[None, :, :] - o[:, None, :]  # relative first: no large coordinates cancel
    t = np.einsum("imj,mj->im", f, m) / (d @ m.T)
    x = t[:, :, None] * d[:, None, :] - f
    inside = np.einsum("imj,imj->im", x, x) <= (r**2)[None, :]
    return np.where(inside & ~own, _positive(t), np.inf)


@dataclass(frozen=True, eq=False)
class _Triangles:
    """Triangles prepared for the edge test, relative to a fixed `origin` (the eye)."""

    origin: np.ndarray  # (3,)
    lines: tuple[np.ndarray, np.ndarray, np.ndarray]  # per edge a -> b: (6, M) [a' x b'; b' - a']
    normal: np.ndarray  # (M, 3) (v2 - v1) x (v3 - v1), unnormalised
    offset: np.ndarray  # (M,) normal . v1'

    @staticmethod
    def of(rows: np.ndarray, origin: np.ndarray) -> _Triangles:
        v = [rows[:, 3 * i : 3 * i + 3] - origin for i in range(3)]  # (M, 3) each
        edges = ((v[1], v[2]), (v[2], v[0]), (v[0], v[1]))
        lines = tuple(
            np.ascontiguousarray(np.vstack([np.cross(a, b).T, (b - a).T])) for a, b in edges
        )
        normal = np.cross(v[1] - v[0], v[2] - v[0])
        return _Triangles(origin, lines, normal, np.einsum("mj,mj->m", normal, v[0]))


def _triangle_t(o, d, tri: _Triangles, own):
    # The edge a -> b as a Pluecker product, with vertices and ray origins taken
    # relative to the eye (so a camera ray has o' = 0 and sees exact relative
    # vertices): d . ((a' - o') x (b' - o')) = d . (a' x b') - (d x o') . (b' - a').
    # The neighbour's edge b -> a is built from the same numbers negated, so the two
    # get opposite values up to the rounding of the six-term sum.
    rel = o - tri.origin
    rays = np.hstack([d, -np.cross(d, rel)])  # (n, 6)
    w0, w1, w2 = (rays @ line for line in tri.lines)  # (n, M) each
    inside = ((w0 >= 0) & (w1 >= 0) & (w2 >= 0)) | ((w0 <= 0) & (w1 <= 0) & (w2 <= 0))
    inside &= (w0 + w1 + w2) != 0.0  # a ray in the triangle's plane misses
    t = (tri.offset[None, :] - rel @ tri.normal.T) / (d @ tri.normal.T)
    return np.where(inside & ~own, _positive(t), np.inf)


_DISTANCE = {
    _SPHERE: _sphere_t,
    _PLANE: _plane_t,
    _TUBE: _tube_t,
    _DISC: _disc_t,
    _TRIANGLE: _triangle_t,
}


def _distances(world: _World, o, d, leaving) -> np.ndarray:
    """(n, C) hit distances of rays (o, d) leaving column `leaving` (-1: none)."""
    t = np.empty((len(o), world.size))
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for kind, prepared in world.prepared.items():
            own = leaving[:, None] == world.columns[kind][None, :]
            t[:, world.places[kind]] = _DISTANCE[kind](o, d, prepared, own)
    return t


def _row_chunks(n: int, world: _World):
    step = max(1, PAIR_BLOCK // max(1, world.size))
    return (slice(i, min(i + step, n)) for i in range(0, n, step))


def _nearest(world: _World, o, d, leaving) -> tuple[np.ndarray, np.ndarray]:
    """Column (-1 on a miss) and distance of each ray's nearest hit: smallest t, then column."""
    col = np.full(len(o), -1, np.int64)
    dist = np.full(len(o), np.inf)
    for s in _row_chunks(len(o), world):
        t = _distances(world, o[s], d[s], leaving[s])
        j = np.argmin(t, axis=1)
        tj = t[np.arange(len(j)), j]
        col[s] = np.where(np.isfinite(tj), j, -1)
        dist[s] = tj
    return col, dist


def _occluded(world: _World, x, to_light, leaving) -> np.ndarray:
    """Whether any surface meets the open segment x + s to_light, 0 < s < 1."""
    out = np.zeros(len(x), bool)
    for s in _row_chunks(len(x), world):
        out[s] = (_distances(world, x[s], to_light[s], leaving[s]) < 1.0).any(axis=1)
    return out


# --- Shading ---------------------------------------------------------------------------


def _normals(world: _World, col: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Unit geometric normal of column `col` at point x, per ray."""
    n = np.empty_like(x)
    kind = world.kind_of[col]
    for k, params in world.params.items():
        sel = kind == k
        if not sel.any():
            continue
        p = params[world.row_of[col[sel]]]
        if k == _SPHERE:
            n[sel] = x[sel] - p[:, :3]
        elif k == _PLANE:
            n[sel] = p[:, :3]
        elif k == _DISC:
            n[sel] = p[:, 3:6]
        elif k == _TUBE:
            f = x[sel] - p[:, :3]
            u = p[:, 3:6]
            n[sel] = f - np.einsum("ij,ij->i", f, u)[:, None] * u
        else:
            n[sel] = world.prepared[_TRIANGLE].normal[world.row_of[col[sel]]]
    return n / np.linalg.norm(n, axis=1, keepdims=True)


def _direct(world: _World, settings: RenderSettings, x, n, col) -> np.ndarray:
    """Unweighted direct light sum_l intensity * colour * max(0, n.l) [/ (pi r^2)], unshadowed."""
    out = np.zeros_like(x)
    for pos, power in zip(world.light_pos, world.light_power, strict=True):
        to_light = pos[None, :] - x
        r_sq = np.einsum("ij,ij->i", to_light, to_light)
        cos = np.einsum("ij,ij->i", n, to_light) / np.sqrt(r_sq)
        lit = np.flatnonzero(cos > 0.0)
        lit = lit[~_occluded(world, x[lit], to_light[lit], col[lit])]
        gain = cos[lit]
        if settings.falloff != "none":
            gain = gain / (math.pi * r_sq[lit])
        out[lit] += gain[:, None] * power[None, :]
    return out


def _radiance(world: _World, settings: RenderSettings, o, d) -> np.ndarray:
    """Radiance along each ray (o, d) under the model, up to `max_depth` surfaces."""
    total = np.zeros_like(o)
    weight = np.ones_like(o)
    ray = np.arange(len(o))  # which sample each live path belongs to
    leaving = np.full(len(o), -1, np.int64)
    background = np.asarray(settings.background, np.float64)
    for surfaces in range(1, settings.max_depth + 1):
        col, t = _nearest(world, o, d, leaving)
        miss = col < 0
        total[ray[miss]] += weight[miss] * background
        hit = ~miss
        ray, o, d, col, t, weight = ray[hit], o[hit], d[hit], col[hit], t[hit], weight[hit]
        x = o + t[:, None] * d
        n = _normals(world, col, x)
        mat = world.material_of[col]
        facing = np.einsum("ij,ij->i", d, n)
        front = facing < 0.0
        flip = ~front & world.two_sided[mat]
        n[flip] = -n[flip]  # two_sided: the normal turned toward the viewer
        shade = front | flip  # back faces of one-sided materials stay black
        ray, x, d, n, col, mat, weight = (a[shade] for a in (ray, x, d, n, col, mat, weight))
        k = world.k[mat][:, None]
        diffuse = (1.0 - k) * world.color[mat] * _direct(world, settings, x, n, col)
        total[ray] += weight * diffuse
        go = (world.k[mat] > 0.0) & (surfaces < settings.max_depth)
        if not go.any():
            break
        ray, x, d, n, col = ray[go], x[go], d[go], n[go], col[go]
        weight = weight[go] * k[go] * world.mirror[mat[go]]
        o, leaving = x, col
        d = d - 2.0 * np.einsum("ij,ij->i", d, n)[:, None] * n
    return total


# --- Camera and image -----------------------------------------------------------------


def _camera_frame(scene: Scene) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Position, forward, left and up of the camera (Mitsuba's look_at)."""
    cam = scene.camera
    eye = np.asarray(cam.position, np.float64)
    forward = _unit(np.subtract(cam.look_at, cam.position))
    left = _unit(np.cross(cam.up, forward))
    return eye, forward, left, np.cross(forward, left)


def _camera_rays(scene, width, height, pixels, strata, rng) -> tuple[np.ndarray, np.ndarray]:
    """Unit camera rays of n x n jittered strata for each pixel, pixel-major."""
    eye, forward, left, up = _camera_frame(scene)
    spp = strata * strata
    sample = np.arange(spp)
    jitter = rng.random((len(pixels), spp, 2))
    fx = (pixels % width)[:, None] + (sample % strata + jitter[..., 0]) / strata
    fy = (pixels // width)[:, None] + (sample // strata + jitter[..., 1]) / strata
    tan_x = math.tan(math.radians(scene.camera.fov) / 2.0)
    sx = (1.0 - 2.0 * fx / width) * tan_x
    sy = (1.0 - 2.0 * fy / height) * tan_x * height / width
    d = forward + sx.reshape(-1, 1) * left + sy.reshape(-1, 1) * up
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    return np.broadcast_to(eye, d.shape).copy(), d


def render_oracle(
    scene: Scene,
    width: int | None = None,
    height: int | None = None,
    spp: int = 16,
    seed: int = 0,
) -> np.ndarray:
    """Render `scene` under the model of docs/scene-format.md, by brute force in float64.

    Parameters
    ----------
    scene : a loaded scene; it must be `in_scope`.
    width, height : image size in pixels; default the scene's. The fov across the
        width is kept, so another aspect ratio shows more or less above and below.
    spp : samples per pixel, a perfect square (n x n strata).
    seed : seed of the oracle's own jitter; another seed gives an independent estimate.

    Returns
    -------
    np.ndarray
        (height, width, 3) float64 linear sRGB.

    Examples
    --------
    >>> image = render_oracle(scene, 64, 48, spp=16)  # doctest: +SKIP
    """
    width = int(width or scene.camera.width)
    height = int(height or scene.camera.height)
    strata = math.isqrt(spp)
    if spp < 1 or strata * strata != spp:
        raise ValueError(f"spp must be a perfect square, got {spp}")
    if not in_scope(scene):
        raise ValueError(f"{triangle_count(scene)} triangles: over the oracle's {MAX_TRIANGLES}")
    world = _build_world(scene)
    rng = np.random.default_rng(seed)
    image = np.zeros((height * width, 3))
    per_block = max(1, RAY_BLOCK // spp)
    for start in range(0, height * width, per_block):
        pixels = np.arange(start, min(start + per_block, height * width))
        o, d = _camera_rays(scene, width, height, pixels, strata, rng)
        radiance = _radiance(world, scene.render, o, d)
        image[pixels] = radiance.reshape(len(pixels), spp, 3).mean(axis=1)
    return image.reshape(height, width, 3)


if __name__ == "__main__":
    from harness.threeway import main

    sys.exit(main())
