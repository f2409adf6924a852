"""The public ray-query API: nearest hits of a batch of rays."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _core
from .core_scene import build_core_scene
from .scene import Scene


@dataclass(frozen=True, eq=False)
class Hits:
    """Nearest hits of N rays o + t d.

    t : float64 (N,), inf on a miss, in units of each direction's length.
    prim : int32 (N,), index of the scene object hit, -1 on a miss.
    kind : int32 (N,), `KIND_CODE` of the primitive hit, -1 on a miss.
    normal : float64 (N, 3), the unflipped unit geometric normal, 0 on a miss.
    """

    t: np.ndarray
    prim: np.ndarray
    kind: np.ndarray
    normal: np.ndarray


def _rays(origins: np.ndarray, directions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    o = np.ascontiguousarray(np.asarray(origins, dtype=np.float64).reshape(-1, 3))
    d = np.ascontiguousarray(np.asarray(directions, dtype=np.float64).reshape(-1, 3))
    if o.shape != d.shape:
        raise ValueError(f"origins {o.shape} and directions {d.shape} differ in shape")
    if not (np.isfinite(o).all() and np.isfinite(d).all()):
        raise ValueError("origins and directions must be finite")
    return o, d


def intersect(
    scene: Scene, origins: np.ndarray, directions: np.ndarray, numerics: str = "robust"
) -> Hits:
    """Nearest hit of each ray (origins[i], directions[i]) against `scene`'s objects.

    `numerics` selects the robust algorithms (default) or a textbook mode of
    `tracer.numerics`, for comparisons.

    Examples
    --------
    >>> hits = intersect(scene, np.zeros((1, 3)), np.array([[0.0, 0.0, 1.0]]))  # doctest: +SKIP
    >>> hits.t, hits.prim
    """
    o, d = _rays(origins, directions)
    t, prim, kind, normal = _core.intersect(build_core_scene(scene, spp=1, numerics=numerics), o, d)
    return Hits(t, prim, kind, normal)


def shadow_query(
    scene: Scene,
    origins: np.ndarray,
    directions: np.ndarray,
    lights: np.ndarray,
    numerics: str = "robust",
) -> np.ndarray:
    """From each ray's nearest hit, is the segment to lights[i] blocked?

    Returns int32 (N,): -1 where the ray misses, 0 where the light is visible, 1
    where it is occluded. The shadow ray leaves on the side the ray arrived from,
    spawned as the renderer spawns its own.
    """
    o, d = _rays(origins, directions)
    lights = np.ascontiguousarray(np.asarray(lights, dtype=np.float64).reshape(-1, 3))
    core = build_core_scene(scene, spp=1, numerics=numerics)
    return _core.shadow_query(core, o, d, lights)


def bounce_query(
    scene: Scene,
    origins: np.ndarray,
    directions: np.ndarray,
    max_bounces: int,
    numerics: str = "robust",
) -> np.ndarray:
    """How many successive mirror reflections (about the geometric normal) each ray
    makes before it escapes, up to `max_bounces`; int32 (N,)."""
    o, d = _rays(origins, directions)
    core = build_core_scene(scene, spp=1, numerics=numerics)
    return _core.bounce_query(core, o, d, int(max_bounces))
