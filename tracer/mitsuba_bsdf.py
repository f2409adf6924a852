"""Mitsuba BSDFs as the model's materials (reference/convert.py's mapping, read backwards).

| Mitsuba                                   | material                                 |
|-------------------------------------------|------------------------------------------|
| `diffuse` (reflectance rgb, default 0.5)  | color, reflectivity 0                    |
| `conductor`, material "none" (default),   | reflectivity 1, mirror_color             |
|   specular_reflectance rgb (default 1)    |                                          |
| `blendbsdf` (weight w, bsdf A then B)     | (1 - w) A + w B: k, colours mixed        |
| `twosided` around any of these            | two_sided = true                         |

A blend of a diffuse A and a mirror B is exactly the model's k = w; other
blends mix both terms linearly, which the model's (1 - k) color + k mirror_color
holds exactly. A conductor with `eta` / `k` (Fresnel) or a preset is no perfect
mirror and is refused, as is every other BSDF.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from . import mitsuba_plugins as mp
from .mitsuba_xml import Where


@dataclass(frozen=True)
class Lobes:
    """A BSDF as the model sees it: diffuse colour, mirror weight k and mirror colour."""

    color: tuple[float, ...]
    k: float
    mirror: tuple[float, ...]


def _mix(a: Lobes, b: Lobes, w: float) -> Lobes:
    if a.k == 0.0 and b.k == 1.0:  # the model's own blend: exact
        return Lobes(a.color, w, b.mirror)
    k = (1.0 - w) * a.k + w * b.k
    diffuse = [
        (1 - w) * (1 - a.k) * x + w * (1 - b.k) * y for x, y in zip(a.color, b.color, strict=True)
    ]
    mirror = [(1 - w) * a.k * x + w * b.k * y for x, y in zip(a.mirror, b.mirror, strict=True)]
    color = tuple(min(1.0, d / (1 - k)) for d in diffuse) if k < 1 else (0.0, 0.0, 0.0)
    tint = tuple(min(1.0, m / k) for m in mirror) if k > 0 else (1.0, 1.0, 1.0)
    return Lobes(color, k, tint)


class BsdfReader:
    """Maps BSDF dictionaries to materials; refs resolve against the scene's entries."""

    def __init__(self, file: Path, scene: dict) -> None:
        self.file = file
        self.scene = scene

    def resolve(self, spec: dict, path: str) -> tuple[dict, str]:
        """A ref's target (and its key path), or `spec` itself."""
        if spec.get("type") != "ref":
            return spec, path
        name = spec.get("id")
        target = self.scene.get(name)
        if not mp.is_plugin(target):
            raise mp.where(spec, path, self.file, "ref").fail(f"no plugin has id '{name}'")
        return target, str(name)

    def material(self, spec: dict, path: str) -> dict:
        """The TOML material table of BSDF `spec` (twosided only outermost)."""
        spec, path = self.resolve(spec, path)
        at = mp.where(spec, path, self.file, "bsdf")
        two_sided = spec["type"] == "twosided"
        if two_sided:
            mp.check_properties(spec, at, ())
            inner = mp.children(spec, "bsdf")
            if len(inner) != 1:
                raise at.fail(
                    "expected exactly one nested BSDF (distinct front and back"
                    " BSDFs are not in the subset)"
                )
            spec, path = self.resolve(inner[0][1], f"{path}.{inner[0][0]}")
        lobes = self.lobes(spec, path)
        return {
            "color": list(lobes.color),
            "reflectivity": lobes.k,
            "mirror_color": list(lobes.mirror),
            "two_sided": two_sided,
        }

    def lobes(self, spec: dict, path: str) -> Lobes:
        spec, path = self.resolve(spec, path)
        at = mp.where(spec, path, self.file, "bsdf")
        kind = spec["type"]
        if kind == "diffuse":
            mp.check_properties(spec, at, ("reflectance",))
            return Lobes(tuple(mp.rgb(spec, at, "reflectance", 0.5)), 0.0, (1.0, 1.0, 1.0))
        if kind == "conductor":
            return self._mirror(spec, at)
        if kind == "blendbsdf":
            mp.check_properties(spec, at, ("weight",))
            w = mp.number(spec, at, "weight", 0.5)
            inner = mp.children(spec, "bsdf")
            if len(inner) != 2 or not 0.0 <= w <= 1.0:
                raise at.fail("expected a weight in [0, 1] and exactly two nested BSDFs")
            a, b = (self.lobes(v, f"{path}.{k}") for k, v in inner)
            return _mix(a, b, w)
        if kind == "twosided":
            raise at.fail("twosided inside another BSDF: the model's two_sided is per material")
        raise mp.refuse(at, "BSDFs: diffuse, conductor as a perfect mirror, blendbsdf, twosided")

    def _mirror(self, spec: dict, at: Where) -> Lobes:
        mp.check_properties(spec, at, ("material", "specular_reflectance"))
        preset = mp.string(spec, at, "material", "none")
        if preset != "none":
            raise at.fail(
                f"material '{preset}' is a Fresnel conductor, not the model's perfect"
                ' mirror (give material "none")'
            )
        tint = mp.rgb(spec, at, "specular_reflectance", 1.0)
        return Lobes((0.0, 0.0, 0.0), 1.0, tuple(tint))
