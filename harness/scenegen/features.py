"""Which feature words a generated scene declares: one rule per word, from a probe render.

The probe is the tracer's own render at 1 spp (the masks record what any
sample saw, so more samples only grow them) at the scene's size when it has
at most the profile's `probe_pixels` (every `small` scene), else at the
largest size of the same aspect within them (a 1080p bench scene of 2,000
primitives would take seconds to probe at full size). A mask counted at a
reduced size is conservative: at full size it covers about as large a share
of more pixels. Pixel-centre rays through `tracer.intersect` add what the
masks do not record (which side of a surface is seen, what a mirror sees).

| word              | declared when (counts are probe pixels)                            |
|-------------------|--------------------------------------------------------------------|
| a primitive kind  | its bit of `kinds` (harness.feature_masks) is set in >= 50 pixels   |
| shadow            | `shadowed` is non-zero in >= 50 pixels                              |
| reflection        | `reflected` is set in >= 50 pixels                                  |
| blend             | >= 50 reflected pixels see a front face with 0 < reflectivity < 1   |
| interreflection   | max_depth >= 3 and >= 50 reflected pixels see a front face with     |
|                   | reflectivity > 0 whose mirror ray meets another such front face     |
| point-light       | some light lights >= 50 pixels (every light is a point light)       |
| multi-light       | at least two lights each light >= 50 pixels                         |
| coloured-light    | a light whose colour's max - min >= 0.2 max lights >= 50 pixels      |
| falloff-none      | the scene sets falloff = "none" and declares point-light            |
| two-sided         | >= 50 pixels see the back face of a two_sided material              |
| camera            | the camera rolls >= 10 degrees or the image is taller than wide     |
| precision         | the camera's look_at is >= 1,000 scene sizes from the origin        |

A light lights a pixel when the pixel's first hit is a front face (or a
two-sided back face) of a material with reflectivity < 1, facing the light,
and the light's bit of `shadowed` is clear there.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

import tracer
from harness.feature_masks import feature_mask
from tracer.scene import KIND_CODE, Scene

from .camera_rays import camera_basis, pixel_rays

# Every declared feature's mask covers at least this many pixels: fewer is a
# few edge pixels, where a per-feature metric would judge noise, not the feature.
MIN_MASK_PIXELS = 50
# A light is coloured when its channels differ by this share of the largest.
COLOURED_SPREAD = 0.2
# The camera word: a roll at least this large (degrees) is a rolled camera.
MIN_ROLL_DEGREES = 10.0
# The precision word: content this many scene sizes from the origin.
PRECISION_OFFSET_SIZES = 1_000.0
# Mirror rays of the interreflection rule leave this fraction of the hit's
# distance from the origin off the surface, well above rounding (1e-16).
SPAWN_OFFSET = 1e-7
# A pixel is black below this linear radiance in every channel.
BLACK = 1e-3


@dataclass(frozen=True)
class Probe:
    """What one low-spp render and its pixel-centre rays showed."""

    result: tracer.RenderResult
    prim: np.ndarray  # (P,) object hit by the pixel-centre ray, -1 on a miss
    front: np.ndarray  # (P,) bool, the hit is a front face (or a two-sided back face)
    back_two_sided: np.ndarray  # (P,) bool, the back face of a two_sided material
    lit: np.ndarray  # (L, P) bool, light i lights the pixel
    mirrored: np.ndarray  # (P,) bool, a reflective front face seeing another one
    blend: np.ndarray  # (P,) bool, a front face of 0 < k < 1


def probe_size(width: int, height: int, max_pixels: int) -> tuple[int, int]:
    """The probe's size: the scene's own, or the same aspect shrunk to `max_pixels`."""
    if width * height <= max_pixels:
        return width, height
    f = math.sqrt(max_pixels / (width * height))
    return max(1, int(width * f)), max(1, int(height * f))


def probe(scene: Scene, max_pixels: int) -> Probe:
    """Render `scene` at 1 spp (its size or smaller) and trace its pixel-centre rays."""
    w, h = probe_size(scene.camera.width, scene.camera.height, max_pixels)
    scene = dataclasses.replace(scene, camera=dataclasses.replace(scene.camera, width=w, height=h))
    result = tracer.render(scene, spp=1)
    o, d = pixel_rays(scene.camera, w, h)
    hits = tracer.intersect(scene, o, d)
    prim = hits.prim
    hit = prim >= 0
    mats = list(scene.objects)
    k = np.array([scene.material_of(b).reflectivity for b in mats] + [0.0])[prim]
    two = np.array([scene.material_of(b).two_sided for b in mats] + [False])[prim]
    facing = np.einsum("ij,ij->i", hits.normal, d) < 0
    front = hit & (facing | two)
    normal = np.where(facing[:, None], hits.normal, -hits.normal)
    p = o + np.where(hit, hits.t, 0.0)[:, None] * d
    shadowed = result.shadowed.reshape(-1)
    lit = np.array(
        [
            front
            & (k < 1)
            & (np.einsum("ij,ij->i", normal, np.subtract(light.position, p)) > 0)
            & ((shadowed >> i) & 1 == 0)
            for i, light in enumerate(scene.lights)
        ]
    )
    reflective = front & (k > 0)
    mirrored = _sees_mirror(scene, p, d, normal, reflective, k, two)
    return Probe(result, prim, front, hit & ~facing & two, lit, mirrored, front & (k > 0) & (k < 1))


def _sees_mirror(scene, p, d, normal, reflective, k, two) -> np.ndarray:
    """Where a reflective front face's mirror ray meets another reflective front face."""
    out = np.zeros(len(p), dtype=bool)
    idx = np.flatnonzero(reflective)
    if idx.size == 0:
        return out
    n = normal[idx]
    r = d[idx] - 2 * np.einsum("ij,ij->i", d[idx], n)[:, None] * n
    scale = np.maximum(1.0, np.abs(p[idx]).max(axis=1, keepdims=True))
    hits = tracer.intersect(scene, p[idx] + n * SPAWN_OFFSET * scale, r)
    mats = list(scene.objects)
    k2 = np.array([scene.material_of(b).reflectivity for b in mats] + [0.0])[hits.prim]
    two2 = np.array([scene.material_of(b).two_sided for b in mats] + [False])[hits.prim]
    facing = np.einsum("ij,ij->i", hits.normal, r) < 0
    out[idx] = (hits.prim >= 0) & (facing | two2) & (k2 > 0)
    return out


def roll_degrees(scene: Scene) -> float:
    """The camera's roll: the angle between its up and the world's +y seen in the image plane."""
    forward, _, up = camera_basis(scene.camera)
    world = np.array([0.0, 1.0, 0.0]) - forward * forward[1]
    if np.linalg.norm(world) < 1e-9:
        return 0.0
    world /= np.linalg.norm(world)
    return math.degrees(math.acos(float(np.clip(world @ up, -1.0, 1.0))))


def scene_size(scene: Scene) -> float:
    """The diagonal of the box around the finite objects (or the viewing distance)."""
    points = []
    for body in scene.objects:
        if body.kind == "sphere":
            points += [np.add(body.center, body.radius), np.subtract(body.center, body.radius)]
        elif body.kind == "cylinder-finite":
            for q in (body.p0, body.p1):
                points += [np.add(q, body.radius), np.subtract(q, body.radius)]
        elif body.kind == "triangle":
            points += [np.asarray(v) for v in body.vertices]
        elif body.kind == "mesh":
            points += [body.vertices.min(axis=0), body.vertices.max(axis=0)]
    if not points:
        return float(np.linalg.norm(np.subtract(scene.camera.look_at, scene.camera.position)))
    pts = np.array(points)
    return float(np.linalg.norm(pts.max(axis=0) - pts.min(axis=0)))


def decide_features(scene: Scene, pr: Probe) -> list[str]:
    """The feature words `scene` declares by the rules above, in `tracer.FEATURES` order."""
    res = pr.result
    words = {kind for kind in KIND_CODE if feature_mask(kind, res).sum() >= MIN_MASK_PIXELS}
    if feature_mask("shadow", res).sum() >= MIN_MASK_PIXELS:
        words.add("shadow")
    reflected = res.reflected.reshape(-1)
    if reflected.sum() >= MIN_MASK_PIXELS:
        words.add("reflection")
    if (reflected & pr.blend).sum() >= MIN_MASK_PIXELS:
        words.add("blend")
    if scene.render.max_depth >= 3 and (reflected & pr.mirrored).sum() >= MIN_MASK_PIXELS:
        words.add("interreflection")
    lighting = [i for i, row in enumerate(pr.lit) if row.sum() >= MIN_MASK_PIXELS]
    if lighting:
        words.add("point-light")
        if scene.render.falloff == "none":
            words.add("falloff-none")
    if len(lighting) >= 2:
        words.add("multi-light")
    if any(_coloured(scene.lights[i].color) for i in lighting):
        words.add("coloured-light")
    if pr.back_two_sided.sum() >= MIN_MASK_PIXELS:
        words.add("two-sided")
    cam = scene.camera
    if roll_degrees(scene) >= MIN_ROLL_DEGREES or cam.height > cam.width:
        words.add("camera")
    size = scene_size(scene)
    if np.linalg.norm(scene.camera.look_at) >= PRECISION_OFFSET_SIZES * size:
        words.add("precision")
    return [w for w in tracer.FEATURES if w in words]


def _coloured(color: tuple[float, float, float]) -> bool:
    return max(color) > 0 and max(color) - min(color) >= COLOURED_SPREAD * max(color)


def lit_fraction(pr: Probe) -> float:
    """Share of the image's pixels brighter than black in some channel."""
    return float((pr.result.image.max(axis=2) > BLACK).mean())


def content_fraction(pr: Probe) -> float:
    """Share of the image's pixels whose centre ray hits an object."""
    return float((pr.prim >= 0).mean())
