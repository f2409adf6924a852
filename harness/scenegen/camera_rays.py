"""Camera rays through pixel centres, as the tracer's pinhole camera casts them.

The orientation is Mitsuba's `look_at` (docs/scene-format.md): `left = up x forward`, so a
point on the camera's +left side lands in the left half of the image; `fov`
spans the width; row 0 is the top row.
"""

from __future__ import annotations

import math

import numpy as np

from tracer.scene import Camera


def camera_basis(camera: Camera) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unit forward, left and up vectors of `camera` (up made orthogonal to forward)."""
    forward = np.subtract(camera.look_at, camera.position, dtype=np.float64)
    forward /= np.linalg.norm(forward)
    left = np.cross(np.asarray(camera.up, np.float64), forward)
    left /= np.linalg.norm(left)
    return forward, left, np.cross(forward, left)


def pixel_rays(camera: Camera, width: int, height: int) -> tuple[np.ndarray, np.ndarray]:
    """Origins and unit directions, (height * width, 3) each, row-major from the top row."""
    forward, left, up = camera_basis(camera)
    half = math.tan(math.radians(camera.fov) / 2)
    u = (1 - 2 * (np.arange(width) + 0.5) / width) * half
    v = (1 - 2 * (np.arange(height) + 0.5) / height) * half * height / width
    uu, vv = np.meshgrid(u, v)
    d = forward + uu[..., None] * left + vv[..., None] * up
    d = d.reshape(-1, 3)
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    o = np.broadcast_to(np.asarray(camera.position, np.float64), d.shape)
    return np.ascontiguousarray(o), d
