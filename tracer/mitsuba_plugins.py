"""What a Mitsuba dictionary entry is, and reading its properties by name.

A plugin dictionary from `tracer.mitsuba_xml` says where it was written (its
`WHERE`); one a Python user built has no such record, so its place is its key
path in the dictionary (``shape_2.bsdf``). Each plugin's accepted properties
are listed where it is mapped; any other property is an error naming it.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from .errors import SceneError
from .mitsuba_xml import WHERE, Transform, Where

# The category of each plugin type the subset knows, for dictionaries (which have no
# tag); types of other categories a scene commonly holds are named so that the error
# says which kind of plugin was refused.
CATEGORY = {
    **dict.fromkeys(
        ("perspective", "thinlens", "orthographic", "radiancemeter", "irradiancemeter", "batch"),
        "sensor",
    ),
    **dict.fromkeys(("hdrfilm", "specfilm"), "film"),
    **dict.fromkeys(("box", "gaussian", "tent", "lanczos", "mitchell", "catmullrom"), "rfilter"),
    **dict.fromkeys(
        ("independent", "stratified", "multijitter", "orthogonal", "ldsampler"), "sampler"
    ),
    **dict.fromkeys(
        (
            "point",
            "area",
            "constant",
            "envmap",
            "spot",
            "directional",
            "directionalarea",
            "projector",
        ),
        "emitter",
    ),
    **dict.fromkeys(
        (
            "sphere",
            "cylinder",
            "disk",
            "rectangle",
            "ply",
            "obj",
            "serialized",
            "cube",
            "shapegroup",
            "instance",
            "bsplinecurve",
            "linearcurve",
            "sdfgrid",
            "ellipsoids",
        ),
        "shape",
    ),
    **dict.fromkeys(
        (
            "diffuse",
            "conductor",
            "roughconductor",
            "dielectric",
            "roughdielectric",
            "thindielectric",
            "plastic",
            "roughplastic",
            "blendbsdf",
            "twosided",
            "principled",
            "mask",
            "bumpmap",
            "normalmap",
            "null",
            "measured",
            "pplastic",
        ),
        "bsdf",
    ),
    **dict.fromkeys(
        (
            "path",
            "direct",
            "volpath",
            "volpathmis",
            "aov",
            "ptracer",
            "prb",
            "moment",
            "stokes",
            "depth",
            "whitted_ref",
        ),
        "integrator",
    ),
}
# Linear sRGB of an equal-energy spectrum of value 1, as Mitsuba's rgb variants turn an
# emitter's one-number <spectrum> into a colour (measured from Mitsuba 3.9.1's point light;
# tests/reference/test_xml_import.py checks it). A reflectance's stays a grey.
EQUAL_ENERGY_RGB = (1.20479393, 0.948291, 0.90891606)
# Property keys that every plugin may carry: its type, its id, and where it was written.
_ALWAYS = ("type", "id", WHERE)


def where(spec: dict, path: str, file: Path, tag: str | None = None) -> Where:
    """Where plugin `spec` was written; a dictionary's key `path` when it has no record."""
    found = spec.get(WHERE)
    if isinstance(found, Where):
        return found
    kind = str(spec.get("type"))
    return Where(file, path, tag or CATEGORY.get(kind, "plugin"), kind)


def is_plugin(value: Any) -> bool:
    return isinstance(value, dict) and "type" in value


def category(value: dict) -> str:
    found = value.get(WHERE)
    return found.tag if isinstance(found, Where) else CATEGORY.get(str(value["type"]), "")


def check_properties(spec: dict, at: Where, allowed: tuple[str, ...]) -> None:
    """Refuse any property of `spec` other than `allowed` (nested plugins are the
    caller's: it lists their keys or reads them by category)."""
    for key, value in spec.items():
        if key in _ALWAYS or key in allowed or is_plugin(value):
            continue
        accepted = ", ".join(allowed) or "none"
        raise at.fail(
            f"property '{key}' is not in the subset the model covers (accepted: "
            f"{accepted}; docs/mitsuba-xml.md)"
        )


def children(spec: dict, of: str) -> list[tuple[str, dict]]:
    """Nested plugins of category `of` with their keys; for BSDFs, refs too (a ref
    inside a plugin names a BSDF: the subset has no other named plugin)."""
    return [
        (k, v)
        for k, v in spec.items()
        if k != WHERE
        and is_plugin(v)
        and (category(v) == of or (of == "bsdf" and v["type"] == "ref"))
    ]


def shown(value: Any) -> str:
    """`value` as an error line quotes it: a nested plugin by its kind, not its dict."""
    if is_plugin(value):
        return f"a {category(value) or 'plugin'} of type '{value['type']}'"
    return repr(value)


def number(spec: dict, at: Where, key: str, default: float) -> float:
    value = spec.get(key, default)
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise at.fail(f"'{key}': expected a finite number, got {shown(value)}")
    return float(value)


def integer(spec: dict, at: Where, key: str, default: int) -> int:
    value = spec.get(key, default)
    if isinstance(value, bool) or not isinstance(value, int):
        raise at.fail(f"'{key}': expected an integer, got {shown(value)}")
    return value


def boolean(spec: dict, at: Where, key: str, default: bool) -> bool:
    value = spec.get(key, default)
    if not isinstance(value, bool):
        raise at.fail(f"'{key}': expected true or false, got {shown(value)}")
    return value


def string(spec: dict, at: Where, key: str, default: str) -> str:
    value = spec.get(key, default)
    if not isinstance(value, str):
        raise at.fail(f"'{key}': expected a string, got {shown(value)}")
    return value


def vec3(spec: dict, at: Where, key: str, default: tuple[float, float, float]) -> list[float]:
    value = spec.get(key, default)
    try:
        out = [float(v) for v in np.asarray(value, dtype=float).reshape(3)]
    except (TypeError, ValueError):
        raise at.fail(f"'{key}': expected 3 numbers, got {shown(value)}") from None
    if not all(math.isfinite(v) for v in out):
        raise at.fail(f"'{key}': expected finite numbers, got {out}")
    return out


def rgb(spec: dict, at: Where, key: str, default: float, emitted: bool = False) -> list[float]:
    """An ``rgb`` or one-number ``spectrum`` value (or a bare number or 3 numbers).

    An `emitted` flat spectrum is Mitsuba's: an equal-energy spectrum's colour
    (`EQUAL_ENERGY_RGB`) times the value; a reflectance's is a uniform grey.
    """
    value = spec.get(key, {"type": "rgb", "value": [default] * 3})
    if is_plugin(value):
        if value["type"] not in ("rgb", "spectrum"):
            raise at.fail(
                f"'{key}': a {value['type']} (a texture) is not in the subset; give an rgb value"
            )
        if value["type"] == "spectrum":
            flat = number(value, at, "value", 1.0)
            return [flat * c for c in EQUAL_ENERGY_RGB] if emitted else [flat] * 3
        value = value.get("value")
    if isinstance(value, int | float) and not isinstance(value, bool):
        value = [value] * 3
    return vec3({key: value}, at, key, (0.0, 0.0, 0.0))


def matrix(spec: dict, at: Where, key: str) -> tuple[np.ndarray, Transform | None]:
    """`key` as a 4x4 float64 matrix (identity when absent) and its `Transform`, if one.

    Accepts a `Transform`, anything with a ``matrix`` attribute (Mitsuba's
    ``ScalarTransform4f``), or 4 rows of 4 numbers.
    """
    value = spec.get(key)
    if value is None:
        return np.eye(4), None
    found = value if isinstance(value, Transform) else None
    raw = value.matrix if hasattr(value, "matrix") else value
    try:
        m = np.array(raw, dtype=float).reshape(4, 4)
    except (TypeError, ValueError):
        raise at.fail(f"'{key}': expected a transform (4x4), got {shown(value)}") from None
    if not np.all(np.isfinite(m)) or not np.allclose(m[3], [0, 0, 0, 1]):
        raise at.fail(f"'{key}': expected a finite affine transform (last row 0 0 0 1)")
    return m, found


def refuse(at: Where, what: str = "") -> SceneError:
    """The error for a plugin outside the subset."""
    detail = f" ({what})" if what else ""
    return at.fail(f"not in the subset the model covers{detail}; see docs/mitsuba-xml.md")
