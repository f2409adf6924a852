"""The Whitted model as a plain Mitsuba integrator: the image only, no AOVs.

Registered as ``whitted_plain``: the bench's anchor, Mitsuba at its best for the
image the conformance integrator (`reference.integrator`, ``whitted_ref``)
computes. It is written against Mitsuba's documented Python integrator API
(`mi.SamplingIntegrator.sample`) and does what ``whitted_ref`` does for the
image, in the same order of operations, and nothing more: no kind table, no
shadow bits, no reflected flag, no mask channels, so its loop carries only the
ray, the radiance, the throughput and the depth, and it needs no shape ids
(the scene may be loaded with Mitsuba's default `optimize=True`, which merges
meshes sharing a BSDF).

| parameter     | type   | meaning                                              | default          |
|---------------|--------|------------------------------------------------------|------------------|
| `max_depth`   | int    | surfaces a path may hit; 1 = no reflected ray        | 4                |
| `falloff`     | string | `inverse-square`, or `none` (drop the 1/(pi r^2))    | `inverse-square` |
| `background`  | string | miss radiance "r,g,b"                                | "0,0,0"          |

Emitters are summed in id order, as ``whitted_ref`` does, so that both add the
same terms in the same order.
"""

from __future__ import annotations

import math

import drjit as dr
import mitsuba as mi

from reference.integrator import _cos, _parse_rgb  # the same parsing and cosine

NAME = "whitted_plain"
_registered: set[str] = set()


def _make_class() -> type:
    """The integrator class for the current variant (its base class is per variant)."""

    class PlainWhittedIntegrator(mi.SamplingIntegrator):
        def __init__(self, props: mi.Properties):
            super().__init__(props)
            self.max_depth = int(props.get("max_depth", 4))
            self.falloff = str(props.get("falloff", "inverse-square"))
            self.background = _parse_rgb(str(props.get("background", "0,0,0")))
            if self.falloff not in ("inverse-square", "none"):
                raise ValueError(f"falloff must be inverse-square or none, not {self.falloff!r}")
            if self.max_depth < 1:
                raise ValueError(f"max_depth must be at least 1, not {self.max_depth}")

        def to_string(self):
            return f"PlainWhittedIntegrator[max_depth={self.max_depth}, falloff={self.falloff}]"

        def _direct(self, scene, emitters, si, bsdf, front):
            """Sum over the lights unoccluded from `si` of eval * I / r^2."""
            ctx = mi.BSDFContext()
            radiance = mi.Spectrum(0.0)
            for emitter in emitters:
                ds, intensity = emitter.sample_direction(si, mi.Point2f(0.5), front)
                wo = si.to_local(ds.d)
                facing = front & (_cos(wo) * _cos(si.wi) > 0.0)
                occluded = scene.ray_test(si.spawn_ray_to(ds.p), facing)
                value = bsdf.eval(ctx, si, wo, facing) * intensity
                if self.falloff == "none":
                    value *= math.pi * dr.square(ds.dist)
                radiance += dr.select(facing & ~occluded, value, 0.0)
            return radiance

        def _mirror(self, si, bsdf, components, active):
            """Weight (k * mirror_color), local direction and presence of the delta lobe."""
            weight = mi.Spectrum(0.0)
            wo = mi.Vector3f(0.0, 0.0, 1.0)
            found = mi.Bool(False)
            for component in range(components):
                ctx = mi.BSDFContext()
                ctx.component = component
                bs, value = bsdf.sample(ctx, si, 0.0, mi.Point2f(0.0), active)
                delta = active & mi.has_flag(bs.sampled_type, mi.BSDFFlags.DeltaReflection)
                weight = dr.select(delta, weight + value, weight)
                wo = dr.select(delta, bs.wo, wo)
                found |= delta
            return weight, wo, found

        @dr.syntax
        def sample(self, scene, sampler, ray, medium=None, active=True):
            emitters = sorted(scene.emitters(), key=lambda e: e.id())
            components = max((s.bsdf().component_count() for s in scene.shapes()), default=1)
            background = mi.Spectrum(self.background)
            ray = mi.Ray3f(ray)
            radiance = mi.Spectrum(0.0)
            beta = mi.Spectrum(1.0)
            active = mi.Bool(active)
            depth = mi.UInt32(0)
            while active:
                si = scene.ray_intersect(ray, active)
                hit = active & si.is_valid()
                radiance += dr.select(active & ~hit, beta * background, 0.0)
                depth = dr.select(hit, depth + 1, depth)
                bsdf = si.bsdf(ray)
                two_sided = mi.has_flag(bsdf.flags(), mi.BSDFFlags.BackSide)
                front = hit & ((_cos(si.wi) > 0.0) | two_sided)
                radiance += beta * self._direct(scene, emitters, si, bsdf, front)
                may_reflect = front & (depth < self.max_depth)
                weight, wo, mirror = self._mirror(si, bsdf, components, may_reflect)
                active = mirror & (dr.max(weight) > 0.0)
                beta *= weight
                ray = si.spawn_ray(si.to_world(wo))
            return radiance, mi.Bool(True), []

    return PlainWhittedIntegrator


def register() -> str:
    """Register ``whitted_plain`` for the current Mitsuba variant (once); return its name.

    A JIT variant only: in `scalar_rgb` the loop would branch on Python booleans,
    and the bench's anchor is the llvm variant.
    """
    variant = mi.variant()
    if variant is None:
        raise RuntimeError("set a Mitsuba variant first (reference.choose_variant)")
    if not dr.is_jit_v(mi.Float):
        raise RuntimeError(f"{NAME} needs a JIT variant (llvm_ad_rgb), not {variant}")
    if variant not in _registered:
        cls = _make_class()
        mi.register_integrator(NAME, lambda props: cls(props))
        _registered.add(variant)
    return NAME
