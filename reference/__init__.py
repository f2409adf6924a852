"""Mitsuba 3 as the reference renderer: scene conversion, Whitted integrator, cache.

Examples
--------
>>> from reference import cached_reference
>>> ref = cached_reference(scene, spp=64)  # doctest: +SKIP
>>> ref.image.shape, ref.kinds.dtype  # doctest: +SKIP
((240, 320, 3), dtype('uint8'))
"""

from reference.cache import REFERENCE_CODE_VERSION, cache_dir, cache_key, cached_reference
from reference.convert import scene_to_dict, shape_kinds
from reference.export_xml import export_xml
from reference.integrator import mask_channel_names
from reference.integrator import register as register_integrator
from reference.render import ReferenceRender, render_reference
from reference.standins import StandIn, stand_ins
from reference.variant import ReferenceUnavailable, choose_variant

__all__ = [
    "REFERENCE_CODE_VERSION",
    "ReferenceRender",
    "ReferenceUnavailable",
    "StandIn",
    "cache_dir",
    "cache_key",
    "cached_reference",
    "choose_variant",
    "export_xml",
    "mask_channel_names",
    "register_integrator",
    "render_reference",
    "scene_to_dict",
    "shape_kinds",
    "stand_ins",
]
