"""The same query through every renderer of the table, scored by one function.

A case states its rays once and how to score an answer; these helpers run the
tracer in each `numerics` mode the case compares, and Mitsuba when asked, and
return the figures keyed by table column.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import numpy as np

import tracer
from tracer.scene import SceneObject

from .record import MITSUBA, numerics_of
from .scenes import scene_of

if TYPE_CHECKING:
    from reference import MitsubaScene

Score = Callable[[np.ndarray, np.ndarray], float]


def mitsuba_scene(objects: Sequence[SceneObject], standin_size: float) -> MitsubaScene:
    """Mitsuba's scene of `objects` for ray queries; Mitsuba is imported only when asked."""
    from reference import MitsubaScene

    return MitsubaScene(objects, standin_size)


def hit_figures(
    objects: Sequence[SceneObject],
    o: np.ndarray,
    d: np.ndarray,
    score: Score,
    modes: Sequence[str],
    mitsuba: bool,
    standin_size: float = 1e4,
) -> dict[str, float | None]:
    """score(t, prim) of the nearest hits, per column (`MITSUBA` is None when skipped)."""
    scene = scene_of(objects)
    out: dict[str, float | None] = {}
    for column in modes:
        hits = tracer.intersect(scene, o, d, numerics=numerics_of(column))
        out[column] = score(hits.t, hits.prim)
    out[MITSUBA] = score(*mitsuba_scene(objects, standin_size).intersect(o, d)) if mitsuba else None
    return out


def _figures(
    objects: Sequence[SceneObject],
    modes: Sequence[str],
    mitsuba: bool,
    standin_size: float,
    score: Callable[[np.ndarray], float],
    traced: Callable[[tracer.Scene, str], np.ndarray],
    referenced: Callable[[MitsubaScene], np.ndarray],
) -> dict[str, float | None]:
    """score() of the tracer's answers in each numerics column, and of Mitsuba's."""
    scene = scene_of(objects)
    out: dict[str, float | None] = {
        column: score(traced(scene, numerics_of(column))) for column in modes
    }
    out[MITSUBA] = score(referenced(mitsuba_scene(objects, standin_size))) if mitsuba else None
    return out


def shadow_figures(
    objects: Sequence[SceneObject],
    o: np.ndarray,
    d: np.ndarray,
    lights: np.ndarray,
    score: Callable[[np.ndarray], float],
    modes: Sequence[str],
    mitsuba: bool,
    standin_size: float = 1e4,
) -> dict[str, float | None]:
    """score(verdicts) of `shadow_query` (-1 miss, 0 lit, 1 occluded), per column."""

    def traced(scene: tracer.Scene, numerics: str) -> np.ndarray:
        return tracer.shadow_query(scene, o, d, lights, numerics=numerics)

    def referenced(reference: MitsubaScene) -> np.ndarray:
        return reference.shadow(o, d, lights)

    return _figures(objects, modes, mitsuba, standin_size, score, traced, referenced)


def bounce_figures(
    objects: Sequence[SceneObject],
    o: np.ndarray,
    d: np.ndarray,
    max_bounces: int,
    score: Callable[[np.ndarray], float],
    modes: Sequence[str],
    mitsuba: bool,
    standin_size: float = 1e4,
) -> dict[str, float | None]:
    """score(bounce counts) of `bounce_query`, per column."""

    def traced(scene: tracer.Scene, numerics: str) -> np.ndarray:
        return tracer.bounce_query(scene, o, d, max_bounces, numerics=numerics)

    def referenced(reference: MitsubaScene) -> np.ndarray:
        return reference.bounce(o, d, max_bounces)

    return _figures(objects, modes, mitsuba, standin_size, score, traced, referenced)
