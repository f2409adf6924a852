"""4x4 affine transforms as Mitsuba's XML builds them (row-major, column vectors).

Each operation of a ``<transform>`` multiplies on the left: ``<translate/>``
then ``<rotate/>`` gives ``R @ T`` (translate first). Angles are degrees, and a
rotation turns counter-clockwise looking down its axis toward the origin, as
Mitsuba's ``Transform4f.rotate``. ``look_at`` is Mitsuba's: columns left, up,
forward, origin, with left = up x forward normalised.
"""

from __future__ import annotations

import math

import numpy as np


def translate(v) -> np.ndarray:
    m = np.eye(4)
    m[:3, 3] = v
    return m


def scale(v) -> np.ndarray:
    return np.diag([float(v[0]), float(v[1]), float(v[2]), 1.0])


def rotate(axis, degrees: float) -> np.ndarray:
    """Rotation about `axis` (any non-zero length) by `degrees` (Rodrigues' formula)."""
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    theta = math.radians(degrees)
    k = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    m = np.eye(4)
    m[:3, :3] = np.eye(3) + math.sin(theta) * k + (1.0 - math.cos(theta)) * (k @ k)
    return m


def look_at(origin, target, up) -> np.ndarray:
    """Mitsuba's look_at: the camera at `origin` facing `target`, `up` in the image's top."""
    o = np.asarray(origin, dtype=float)
    forward = np.asarray(target, dtype=float) - o
    forward /= np.linalg.norm(forward)
    left = np.cross(np.asarray(up, dtype=float), forward)
    left /= np.linalg.norm(left)
    new_up = np.cross(forward, left)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = left, new_up, forward, o
    return m


def apply_point(m: np.ndarray, p) -> np.ndarray:
    return m[:3, :3] @ np.asarray(p, dtype=float) + m[:3, 3]


def apply_points(m: np.ndarray, points: np.ndarray) -> np.ndarray:
    """(N, 3) points through affine `m`."""
    return points @ m[:3, :3].T + m[:3, 3]


def similarity_scale(m: np.ndarray, tolerance: float) -> float | None:
    """The uniform scale s of `m`'s linear part when it is s times a rotation
    (within `tolerance`, relative), else None (a shear, or scales that differ per axis)."""
    linear = m[:3, :3]
    gram = linear.T @ linear
    s2 = float(np.trace(gram)) / 3.0
    if s2 <= 0.0 or not np.allclose(gram, s2 * np.eye(3), rtol=0.0, atol=tolerance * s2):
        return None
    return math.sqrt(s2)
