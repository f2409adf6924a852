"""The model (docs/scene-format.md) in closed form for diffuse planes, spheres and point lights.

An independent float64 evaluation of a scene's pixels, for the scenes where
Mitsuba is known to be wrong: each pixel's box filter is integrated on a
regular `sub` x `sub` grid of film points; each point's camera ray meets the
nearest plane or sphere analytically, and each light counts when no surface
crosses the open segment to it (exact tests, no epsilon: a point on a plane
or sphere cannot be shadowed by its own flat or convex surface from a light
in front of it). A pixel whose grid points all agree on what they see (the
object and which lights are occluded) is `uniform`: the pixel integral of a
smooth function, which a renderer's stratified estimate must match closely.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

import tracer
from tracer.scene import Plane, Sphere


@dataclass(frozen=True)
class ClosedFormImage:
    """The closed-form image (H, W, 3) and where its pixels are uniform (H, W)."""

    image: np.ndarray
    uniform: np.ndarray
    shadowed: np.ndarray  # (H, W) bool: uniform pixels with every light occluded


def camera_rays(scene: tracer.Scene, fx: np.ndarray, fy: np.ndarray):
    """Unit camera rays through film points (pixels from the top-left), Mitsuba's look_at."""
    cam = scene.camera
    pos = np.asarray(cam.position, float)
    fwd = np.asarray(cam.look_at, float) - pos
    fwd /= np.linalg.norm(fwd)
    left = np.cross(np.asarray(cam.up, float), fwd)
    left /= np.linalg.norm(left)
    up = np.cross(fwd, left)
    tan = np.tan(np.radians(cam.fov) / 2)
    sx = (1 - 2 * fx / cam.width) * tan
    sy = (1 - 2 * fy / cam.height) * tan * cam.height / cam.width
    d = fwd + sx[:, None] * left + sy[:, None] * up
    return np.broadcast_to(pos, d.shape), d / np.linalg.norm(d, axis=1, keepdims=True)


def _hit_t(obj, o: np.ndarray, d: np.ndarray, t_max: np.ndarray) -> np.ndarray:
    """t in (0, t_max) of each ray's nearest crossing of `obj`, inf where none."""
    if isinstance(obj, Plane):
        n = np.asarray(obj.normal, float)
        denom = d @ n
        with np.errstate(divide="ignore", invalid="ignore"):
            t = -(o @ n + obj.d) / denom
    else:
        f = o - np.asarray(obj.center, float)
        a = np.einsum("ij,ij->i", d, d)
        b = np.einsum("ij,ij->i", f, d)
        c = np.einsum("ij,ij->i", f, f) - obj.radius**2
        disc = b * b - a * c
        root = np.sqrt(np.maximum(disc, 0))
        t0, t1 = (-b - root) / a, (-b + root) / a
        t = np.where(t0 > 0, t0, t1)
        t = np.where(disc >= 0, t, np.inf)
    return np.where((t > 0) & (t < t_max), t, np.inf)


def _normal(obj, p: np.ndarray) -> np.ndarray:
    if isinstance(obj, Plane):
        n = np.asarray(obj.normal, float)
        return np.broadcast_to(n / np.linalg.norm(n), p.shape)
    return (p - np.asarray(obj.center, float)) / obj.radius


def _shade(scene, objects, p, n, which, albedo):
    """Direct light at points p (normal n) on object `which`; and the occluded-light bits."""
    out = np.zeros_like(p)
    bits = np.zeros(len(p), np.int64)
    for i, light in enumerate(scene.lights):
        to = np.asarray(light.position, float) - p
        blocked = np.zeros(len(p), bool)
        for j, obj in enumerate(objects):
            other = which != j  # a flat or convex surface never shadows itself
            blocked |= other & np.isfinite(_hit_t(obj, p, to, np.ones(len(p))))
        r2 = np.einsum("ij,ij->i", to, to)
        cos = np.maximum(0, np.einsum("ij,ij->i", n, to) / np.sqrt(r2))
        power = light.intensity * np.asarray(light.color)
        falloff = np.pi * r2 if scene.render.falloff == "inverse-square" else np.ones_like(r2)
        out += np.where(blocked, 0, cos / falloff)[:, None] * power * albedo
        bits |= blocked.astype(np.int64) << i
    return out, bits


def radiance(scene: tracer.Scene, o: np.ndarray, d: np.ndarray):
    """Radiance of camera rays (diffuse planes and spheres only), the object hit, light bits."""
    objects = scene.objects
    if not all(isinstance(x, Plane | Sphere) for x in objects) or scene.has_reflection:
        raise ValueError("the closed form covers diffuse planes and spheres only")
    t = np.full(len(o), np.inf)
    which = np.full(len(o), -1)
    for j, obj in enumerate(objects):
        tj = _hit_t(obj, o, d, t)
        which = np.where(np.isfinite(tj), j, which)
        t = np.minimum(t, tj)
    out = np.tile(np.asarray(scene.render.background, float), (len(o), 1))
    bits = np.zeros(len(o), np.int64)
    for j, obj in enumerate(objects):
        m = which == j
        p = o[m] + t[m, None] * d[m]
        n = _normal(obj, p)
        front = np.einsum("ij,ij->i", n, d[m]) < 0  # one-sided: the back gets black
        albedo = np.asarray(scene.material_of(obj).color, float)
        value, b = _shade(scene, objects, p, n, np.full(len(p), j), albedo)
        out[m] = np.where(front[:, None], value, 0)
        bits[m] = b
    return out, which, bits


def closed_form_image(scene: tracer.Scene, sub: int = 8) -> ClosedFormImage:
    """The pixel integrals of `scene` on a `sub` x `sub` grid per pixel."""
    w, h = scene.camera.width, scene.camera.height
    offsets = (np.arange(sub) + 0.5) / sub
    ys, xs, oy, ox = np.meshgrid(np.arange(h), np.arange(w), offsets, offsets, indexing="ij")
    o, d = camera_rays(scene, (xs + ox).ravel(), (ys + oy).ravel())
    value, which, bits = radiance(scene, np.array(o), d)
    value = value.reshape(h, w, sub * sub, 3)
    key = (which * 64 + bits).reshape(h, w, sub * sub)
    uniform = (key == key[..., :1]).all(axis=2)
    all_lights = (1 << len(scene.lights)) - 1
    shadowed = uniform & (which.reshape(h, w, -1)[..., 0] >= 0)
    shadowed &= bits.reshape(h, w, -1)[..., 0] == all_lights
    return ClosedFormImage(value.mean(axis=2), uniform, shadowed)
