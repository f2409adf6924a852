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


class RayQueries:
    """`scene` built once in the core for any number of batches of ray queries.

    The module functions `intersect`, `shadow_query` and `bounce_query` build the
    core scene (its BVH and grids) on every call; a caller with many batches
    against one scene keeps one of these instead.

    Examples
    --------
    >>> rays = RayQueries(scene)  # doctest: +SKIP
    >>> rays.intersect(origins, directions).t  # doctest: +SKIP
    """

    def __init__(self, scene: Scene, numerics: str = "robust") -> None:
        self.scene, self.numerics = scene, numerics
        self._core = build_core_scene(scene, spp=1, numerics=numerics)

    def intersect(self, origins: np.ndarray, directions: np.ndarray) -> Hits:
        """Nearest hit of each ray (origins[i], directions[i]) against the scene's objects."""
        o, d = _rays(origins, directions)
        return Hits(*_core.intersect(self._core, o, d))

    def shadow_query(
        self, origins: np.ndarray, directions: np.ndarray, lights: np.ndarray
    ) -> np.ndarray:
        """From each ray's nearest hit, is the segment to lights[i] blocked?

        Returns int32 (N,): -1 where the ray misses, 0 where the light is visible, 1
        where it is occluded. The shadow ray leaves on the side the ray arrived from,
        spawned as the renderer spawns its own.
        """
        o, d = _rays(origins, directions)
        lights = np.ascontiguousarray(np.asarray(lights, dtype=np.float64).reshape(-1, 3))
        return _core.shadow_query(self._core, o, d, lights)

    def bounce_query(
        self, origins: np.ndarray, directions: np.ndarray, max_bounces: int
    ) -> np.ndarray:
        """How many successive mirror reflections (about the geometric normal) each ray
        makes before it escapes, up to `max_bounces`; int32 (N,)."""
        o, d = _rays(origins, directions)
        return _core.bounce_query(self._core, o, d, int(max_bounces))


def intersect(
    scene: Scene, origins: np.ndarray, directions: np.ndarray, numerics: str = "robust"
) -> Hits:
    """Nearest hit of each ray (origins[i], directions[i]) against `scene`'s objects.

    `numerics` selects the robust algorithms (default) or a textbook mode of
    `tracer.numerics`, for comparisons. Builds the core scene for this call alone
    (`RayQueries` keeps it for many).

    Examples
    --------
    >>> hits = intersect(scene, np.zeros((1, 3)), np.array([[0.0, 0.0, 1.0]]))  # doctest: +SKIP
    >>> hits.t, hits.prim
    """
    return RayQueries(scene, numerics).intersect(origins, directions)


def shadow_query(
    scene: Scene,
    origins: np.ndarray,
    directions: np.ndarray,
    lights: np.ndarray,
    numerics: str = "robust",
) -> np.ndarray:
    """`RayQueries.shadow_query` on a core scene built for this call alone."""
    return RayQueries(scene, numerics).shadow_query(origins, directions, lights)


def bounce_query(
    scene: Scene,
    origins: np.ndarray,
    directions: np.ndarray,
    max_bounces: int,
    numerics: str = "robust",
) -> np.ndarray:
    """`RayQueries.bounce_query` on a core scene built for this call alone."""
    return RayQueries(scene, numerics).bounce_query(origins, directions, max_bounces)
