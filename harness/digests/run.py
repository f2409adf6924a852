"""Render a scene in every image mode and variant, and check the variants agree."""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import tracer
from tracer import _core

from .digest import RenderDigest, digest_render, pixels_differing
from .grid import ImageMode, Variant, forced_box_test, image_modes, reduced, variants


@dataclass(frozen=True)
class Disagreement:
    """A variant whose render differs from its image mode's reference variant: a bug."""

    variant: str
    reference: str
    arrays: tuple[str, ...]
    pixels: int
    rays: tuple[int, int] | None

    def describe(self) -> str:
        what = f"{', '.join(self.arrays) or 'no array'} differ in {self.pixels} pixels"
        if self.rays:
            what += f", rays {self.rays[0]} vs {self.rays[1]}"
        return f"{self.variant} vs {self.reference}: {what}"


@dataclass
class ModeResult:
    """One scene x image mode: the reference variant's digest, what disagreed, the time."""

    digest: RenderDigest
    variants: tuple[str, ...]
    disagreements: list[Disagreement] = field(default_factory=list)
    seconds: float = 0.0  # wall time of the renders
    cpu_seconds: float = 0.0  # CPU time of this process over the mode, all threads


def render_variant(
    scene: tracer.Scene, mode: ImageMode, variant: Variant, faults: Sequence[str] = ()
) -> tracer.RenderResult:
    """`scene` rendered in `mode` by `variant` (its box test checked with the core)."""
    with forced_box_test(variant.box_test):
        if variant.box_test and _core.box_test() != variant.box_test:
            raise RuntimeError(
                f"asked for box test {variant.box_test}, core has {_core.box_test()}"
            )
        return tracer.render(
            scene,
            spp=mode.spp,
            threads=variant.threads,
            faults=faults,
            numerics=mode.numerics,
            adaptive=mode.adaptive,
            specialise=variant.specialise,
            dispatch=variant.dispatch,
        )


def disagreement(
    ref: tracer.RenderResult, other: tracer.RenderResult, ref_v: Variant, v: Variant
) -> Disagreement | None:
    """None where `other` (by variant `v`) has `ref`'s bytes (and rays, where `v` keeps them)."""
    arrays, pixels = pixels_differing(ref, other)
    rays = (ref.rays, other.rays) if v.same_rays and ref.rays != other.rays else None
    if not arrays and rays is None:
        return None
    return Disagreement(v.name, ref_v.name, arrays, pixels, rays)


def render_mode(scene: tracer.Scene, mode: ImageMode, faults: Sequence[str] = ()) -> ModeResult:
    """Every variant of `mode`; the first's digest, and each other that disagrees with it."""
    todo = [v for v in variants(mode) if not (faults and v.dispatch == "virtual")]
    ref = render_variant(scene, mode, todo[0], faults)
    result = ModeResult(digest_render(ref), tuple(v.name for v in todo), seconds=ref.seconds)
    for v in todo[1:]:
        other = render_variant(scene, mode, v, faults)
        result.seconds += other.seconds
        if d := disagreement(ref, other, todo[0], v):
            result.disagreements.append(d)
    return result


def render_scene(
    path: Path,
    side: int | None,
    modes: Sequence[ImageMode] | None = None,
    faults: Sequence[str] = (),
    on_mode: Callable[[ImageMode, ModeResult], None] | None = None,
) -> dict[str, ModeResult]:
    """Each image mode's result for the scene at `path` (long side `side`; None: own size)."""
    scene = reduced(tracer.load_scene(path), side)
    out = {}
    for mode in modes or image_modes():
        start = time.process_time()
        out[mode.name] = render_mode(scene, mode, faults)
        out[mode.name].cpu_seconds = time.process_time() - start
        if on_mode:
            on_mode(mode, out[mode.name])
    return out
