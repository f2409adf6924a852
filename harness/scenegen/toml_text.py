"""A drawn scene as TOML text in the project's format (docs/scene-format.md, `tracer/loader.py`).

Numbers are rounded to a grid of 1e-5 of the scene's scale (so files stay
readable and the coordinates of far-moved scenes keep their digits), then
written by `repr`, which round-trips floats exactly: what the generator
probed is what the file says.
"""

from __future__ import annotations

import json
import math

from .draw import SceneSpec

# Decimal digits kept below the scene's scale: 1e-5 of its size is far below a
# pixel at any resolution the profiles allow (1920 pixels across the view).
DIGITS_BELOW_SCALE = 5


def _number(x: float, decimals: int) -> str:
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, int):
        return str(x)
    r = round(float(x), decimals)
    if r == int(r) and abs(r) < 1e15:
        return f"{int(r)}.0"
    return repr(r)


def _value(v, decimals: int) -> str:
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list | tuple):
        return "[" + ", ".join(_value(x, decimals) for x in v) + "]"
    return _number(v, decimals)


def _table(header: str, body: dict, decimals: int) -> list[str]:
    return [header] + [f"{k} = {_value(v, decimals)}" for k, v in body.items()] + [""]


def scene_toml(spec: SceneSpec, title: str, features: list[str], description: str) -> str:
    """The TOML text of `spec`, declaring `features`."""
    decimals = max(0, DIGITS_BELOW_SCALE - math.floor(math.log10(spec.scale)))
    head = {"title": title, "features": features, "description": description}
    lines = _table("[scene]", head, decimals)
    lines += _table("[camera]", spec.camera, decimals)
    lines += _table("[render]", spec.render, 3)
    for name, body in spec.materials.items():
        lines += _table(f"[materials.{name}]", body, 3)
    for light in spec.lights:
        lines += _table("[[lights]]", {"position": light["position"]}, decimals)[:-1]
        if "color" in light:
            lines.append(f"color = {_value(light['color'], 3)}")
        intensity = float(f"{light['intensity']:.6g}")
        lines += [f"intensity = {intensity!r}", ""]
    for body in spec.objects:
        lines += _table("[[objects]]", body, decimals)
    return "\n".join(lines)
