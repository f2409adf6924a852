"""Mitsuba 3 as the reference renderer: scene conversion, Whitted integrator, cache.

The only package that imports Mitsuba: the harness asks it for references
(`cached_reference`, `render_reference`), the bench's Mitsuba configurations
(`mitsuba_renders`, `anchor_render`, `aov_render`; the anchor `render_anchor`,
without mask AOVs), ray queries (`MitsubaScene`) and what ran
(`variant_and_version`).

The names below are imported when first asked for (PEP 562), so that
`reference.key`, which needs no Mitsuba, can be imported where Mitsuba is not
installed (`tracer conform --refs DIR`).

Examples
--------
>>> from reference import cached_reference
>>> ref = cached_reference(scene, spp=64)  # doctest: +SKIP
>>> ref.image.shape, ref.kinds.dtype  # doctest: +SKIP
((240, 320, 3), dtype('uint8'))
"""

from __future__ import annotations

import importlib

# Each public name and the module that defines it.
_HOMES = {
    "REFERENCE_CODE_VERSION": "reference.key",
    "AnchorRender": "reference.anchor",
    "render_anchor": "reference.anchor",
    "cache_dir": "reference.cache",
    "cache_key": "reference.cache",
    "cached_reference": "reference.cache",
    "scene_to_dict": "reference.convert",
    "shape_kinds": "reference.convert",
    "export_xml": "reference.export_xml",
    "mask_channel_names": "reference.integrator",
    "register_integrator": "reference.integrator",
    "ReferenceRender": "reference.render",
    "render_reference": "reference.render",
    "StandIn": "reference.standins",
    "stand_ins": "reference.standins",
    "ReferenceUnavailable": "reference.variant",
    "choose_variant": "reference.variant",
    "variant_and_version": "reference.variant",
    "mitsuba_renders": "reference.bench_renders",
    "anchor_render": "reference.bench_renders",
    "aov_render": "reference.bench_renders",
    "MitsubaScene": "reference.ray_queries",
}
# Names that differ from the defining module's own.
_RENAMED = {"register_integrator": "register"}
__all__ = sorted(_HOMES)


def __getattr__(name: str):
    if name not in _HOMES:
        raise AttributeError(f"module 'reference' has no attribute {name!r}")
    value = getattr(importlib.import_module(_HOMES[name]), _RENAMED.get(name, name))
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return __all__
