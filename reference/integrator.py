"""The deterministic Whitted integrator of the model (docs/scene-format.md), as a Mitsuba plugin.

Registered as ``whitted_ref``. Per camera sample it follows one path: at each
front-side hit it adds every point light (no random light choice) whose open
segment to the hit is unoccluded, then follows only the mirror (delta
reflection) lobe. It draws no random numbers of its own, so the image depends
only on the sampler's pixel positions.

| parameter     | type   | meaning                                              | default          |
|---------------|--------|------------------------------------------------------|------------------|
| `max_depth`   | int    | surfaces a path may hit; 1 = no reflected ray        | 4                |
| `falloff`     | string | `inverse-square`, or `none` (drop the 1/(pi r^2))    | `inverse-square` |
| `background`  | string | miss radiance "r,g,b"                                | "0,0,0"          |
| `shape_kinds` | string | "shape_id=kind_code,..." (`reference.convert`)       | ""               |
| `light_count` | int    | number of point lights; emitters are ordered by id   | 0                |
| `masks`       | bool   | output the mask channels below (false: RGB only)     | true             |

Mask channels (AOVs, box-filtered like the image, one value per sample):
`kind_<name>` for each of `tracer.scene.PRIMITIVE_KINDS` (1 where the camera
ray's first hit is of that kind), `shadow_<i>` per light (1 where, at a
front-side first hit facing the light, light i is occluded) and `reflected`
(1 where the path followed a reflected ray). With `masks = false` there are
none, so the film holds a plain RGB image (what `mi.util.write_bitmap` and the
`mitsuba` command write) and shapes need no `shape_kinds` entry.

Mitsuba facts this relies on: a BSDF's `eval` includes the cosine, so
``eval * I / r^2`` is the model's ``(1-k) color I cos / (pi r^2)``; one-sided
BSDFs return 0 from behind; `blendbsdf` asked for one component (`ctx.component`)
samples only that lobe and scales it by its weight, so the conductor's
component of a blend gives exactly ``k * mirror_color``.
"""

from __future__ import annotations

import math

import drjit as dr
import mitsuba as mi

from tracer.scene import KIND_CODE, PRIMITIVE_KINDS

NAME = "whitted_ref"
# Kind code of "no surface" in the kind table (codes are small integers).
NO_KIND = 255
# Shadow bits live in one uint32 per sample.
MAX_LIGHTS = 32
_registered: set[str] = set()


def mask_channel_names(light_count: int) -> list[str]:
    """Names of the AOV channels, in output order (after R, G, B)."""
    kinds = [f"kind_{name.replace('-', '_')}" for name in PRIMITIVE_KINDS]
    return kinds + [f"shadow_{i:03d}" for i in range(light_count)] + ["reflected"]


def _parse_kinds(text: str) -> dict[str, int]:
    pairs = (item.rsplit("=", 1) for item in text.split(",") if item)
    return {sid: int(code) for sid, code in pairs}


def _parse_rgb(text: str) -> list[float]:
    values = [float(v) for v in text.split(",")]
    if len(values) != 3:
        raise ValueError(f"background must be 'r,g,b', not {text!r}")
    return values


def _cos(v):
    return mi.Frame3f.cos_theta(v)


def _make_class() -> type:
    """The integrator class for the current variant (its base class is per variant)."""

    class WhittedIntegrator(mi.SamplingIntegrator):
        def __init__(self, props: mi.Properties):
            super().__init__(props)
            self.max_depth = int(props.get("max_depth", 4))
            self.falloff = str(props.get("falloff", "inverse-square"))
            self.background = _parse_rgb(str(props.get("background", "0,0,0")))
            self.kinds = _parse_kinds(str(props.get("shape_kinds", "")))
            self.light_count = int(props.get("light_count", 0))
            self.masks = bool(props.get("masks", True))
            if self.falloff not in ("inverse-square", "none"):
                raise ValueError(f"falloff must be inverse-square or none, not {self.falloff!r}")
            if not 0 <= self.light_count <= MAX_LIGHTS:
                raise ValueError(f"at most {MAX_LIGHTS} lights, not {self.light_count}")
            if self.max_depth < 1:
                raise ValueError(f"max_depth must be at least 1, not {self.max_depth}")
            self._prepared = None

        def aov_names(self):
            return mask_channel_names(self.light_count) if self.masks else []

        def to_string(self):
            return f"WhittedIntegrator[max_depth={self.max_depth}, falloff={self.falloff}]"

        # -- per-scene tables, built on first use ------------------------------
        def _prepare(self, scene):
            """Emitters (by id), BSDF component count and kind table of `scene`.

            Cached on the identity of the scene's shapes and emitters, not on
            `id(scene)`: a Python id is reused once its object is freed, so a
            later scene could find an earlier scene's table. The cache holds
            the shape and emitter objects themselves, so none of them can be
            freed and replaced by another at the same address while the entry
            lives; and the table is a function of exactly those objects (and of
            this integrator's own `shape_kinds`). Holding them makes no cycle:
            the scene owns this integrator, but no shape or emitter refers back.
            """
            shapes = list(scene.shapes())
            emitters = sorted(scene.emitters(), key=lambda e: e.id())
            key = shapes + emitters
            cached = self._prepared
            if cached is not None and len(cached[0]) == len(key):
                if all(a is b for a, b in zip(cached[0], key, strict=True)):
                    return cached[1:]
            if len(emitters) != self.light_count:
                raise ValueError(f"scene has {len(emitters)} emitters, expected {self.light_count}")
            missing = [s.id() for s in shapes if s.id() not in self.kinds]
            if missing and self.masks:
                hint = ""
                if "" in missing:
                    hint = (
                        "; a shape with an empty id is Mitsuba's merge of meshes sharing "
                        "a BSDF: load with optimize=False (reference.convert.load_scene_dict)"
                    )
                raise ValueError(f"no primitive kind given for shapes {missing}{hint}")
            components = max((s.bsdf().component_count() for s in shapes), default=1)
            table = self._kind_table(shapes)
            self._prepared = (key, emitters, components, table)
            return emitters, components, table

        def _kind_table(self, shapes):
            if not dr.is_jit_v(mi.Float):
                return {s.id(): self.kinds.get(s.id(), NO_KIND) for s in shapes}
            # A JIT ShapePtr is the shape's registry id: index a table by it.
            rids = [int(dr.reinterpret_array(mi.UInt32, mi.ShapePtr(s))[0]) for s in shapes]
            values = [NO_KIND] * (max(rids, default=0) + 1)
            for rid, shape in zip(rids, shapes, strict=True):
                values[rid] = self.kinds.get(shape.id(), NO_KIND)
            return mi.UInt32(values)

        def _kind_of(self, si, table, hit):
            if not dr.is_jit_v(mi.Float):
                return table[si.shape.id()] if hit else NO_KIND
            rid = dr.reinterpret_array(mi.UInt32, si.shape)
            return dr.select(hit, dr.gather(mi.UInt32, table, rid, hit), NO_KIND)

        # -- the two terms of the model ---------------------------------------
        def _direct(self, scene, emitters, si, bsdf, front):
            """Sum over unoccluded lights of eval * I / r^2, and the shadowed-light bits."""
            ctx = mi.BSDFContext()
            radiance = mi.Spectrum(0.0)
            bits = mi.UInt32(0)
            for i, emitter in enumerate(emitters):
                ds, intensity = emitter.sample_direction(si, mi.Point2f(0.5), front)
                wo = si.to_local(ds.d)
                # Facing the light on the viewer's side (two-sided BSDFs flip both).
                facing = front & (_cos(wo) * _cos(si.wi) > 0.0)
                occluded = scene.ray_test(si.spawn_ray_to(ds.p), facing)
                value = bsdf.eval(ctx, si, wo, facing) * intensity
                if self.falloff == "none":
                    value *= math.pi * dr.square(ds.dist)
                radiance += dr.select(facing & ~occluded, value, 0.0)
                bits |= dr.select(facing & occluded, mi.UInt32(1 << i), mi.UInt32(0))
            return radiance, bits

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

        def _shade(self, scene, emitters, components, si, ray, hit, may_reflect):
            """Direct light, shadow bits, and the mirror lobe (weight, direction, presence)."""
            if not dr.is_jit_v(mi.Float) and not hit:
                # Scalar misses have no BSDF to ask.
                return mi.Spectrum(0.0), 0, (mi.Spectrum(0.0), mi.Vector3f(0.0, 0.0, 1.0), False)
            bsdf = si.bsdf(ray)
            two_sided = mi.has_flag(bsdf.flags(), mi.BSDFFlags.BackSide)
            front = hit & ((_cos(si.wi) > 0.0) | two_sided)
            direct, bits = self._direct(scene, emitters, si, bsdf, front)
            return direct, bits, self._mirror(si, bsdf, components, front & may_reflect)

        @dr.syntax
        def sample(self, scene, sampler, ray, medium=None, active=True):
            emitters, components, table = self._prepare(scene)
            background = mi.Spectrum(self.background)
            ray = mi.Ray3f(ray)
            radiance = mi.Spectrum(0.0)
            beta = mi.Spectrum(1.0)
            active = mi.Bool(active)
            depth = mi.UInt32(0)
            kind = mi.UInt32(NO_KIND)
            shadowed = mi.UInt32(0)
            reflected = mi.Bool(False)
            while active:
                # Intersect; a miss returns the background (after a reflection too).
                si = scene.ray_intersect(ray, active)
                hit = active & si.is_valid()
                radiance += dr.select(active & ~hit, beta * background, 0.0)
                depth = dr.select(hit, depth + 1, depth)
                first = hit & (depth == 1)
                kind = dr.select(first, self._kind_of(si, table, first), kind)

                # Direct light at front-side hits; a one-sided back side is black.
                may_reflect = hit & (depth < self.max_depth)
                direct, bits, (weight, wo, mirror) = self._shade(
                    scene, emitters, components, si, ray, hit, may_reflect
                )
                radiance += beta * direct
                shadowed = dr.select(first, bits, shadowed)

                # Reflection (k > 0), while the path may hit another surface; the
                # mask counts it even when the tint is black, the path stops then.
                reflected |= mirror
                active = mirror & (dr.max(weight) > 0.0)
                beta *= weight
                ray = si.spawn_ray(si.to_world(wo))

            masks = [mi.Float(kind == KIND_CODE[name]) for name in PRIMITIVE_KINDS]
            masks += [mi.Float((shadowed >> i) & 1) for i in range(self.light_count)]
            masks.append(mi.Float(reflected))
            return radiance, mi.Bool(True), masks if self.masks else []

    return WhittedIntegrator


def register() -> str:
    """Register ``whitted_ref`` for the current Mitsuba variant (once) and return its name."""
    variant = mi.variant()
    if variant is None:
        raise RuntimeError("set a Mitsuba variant first (reference.choose_variant)")
    if variant not in _registered:
        cls = _make_class()
        mi.register_integrator(NAME, lambda props: cls(props))
        _registered.add(variant)
    return NAME
