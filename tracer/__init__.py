"""A Whitted ray tracer: the model of the tutorial "Primitives and Multiple Light Sources".

Load a scene, render it, query rays:

>>> import tracer
>>> scene = tracer.load_scene("scenes/sphere-one-light.toml")  # doctest: +SKIP
>>> result = tracer.render(scene, spp=16)  # doctest: +SKIP
>>> tracer.write_image(result.image, "out.png")  # doctest: +SKIP
"""

from .errors import OutputError, SceneError
from .faults import FAULTS
from .image_io import write_image
from .image_read import read_image
from .intersect import Hits, RayQueries, bounce_query, intersect, shadow_query
from .loader import FEATURES, load_dict, load_scene, parse_scene
from .numerics import NUMERICS
from .plan import Plan, explain, make_plan
from .render import DECISIONS, RenderResult, render
from .scene import KIND_CODE, PRIMITIVE_KINDS, Scene

__version__ = "0.1.0"

__all__ = [
    "DECISIONS",
    "FAULTS",
    "FEATURES",
    "KIND_CODE",
    "NUMERICS",
    "PRIMITIVE_KINDS",
    "Hits",
    "OutputError",
    "Plan",
    "RenderResult",
    "Scene",
    "SceneError",
    "RayQueries",
    "bounce_query",
    "explain",
    "intersect",
    "load_dict",
    "load_scene",
    "make_plan",
    "parse_scene",
    "read_image",
    "render",
    "shadow_query",
    "write_image",
    "__version__",
]
