"""Scenes built in code for the hard cases: a minimal valid header, then the objects.

The cases query rays (`tracer.intersect`, `shadow_query`, `bounce_query`), so
the camera and the scene's own light matter only to `tracer.render`; the
objects are frozen dataclasses put in with `dataclasses.replace`, which also
lets a case hold what a scene file may not (a mesh with degenerate faces).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from pathlib import Path

import tracer
from tracer.scene import PointLight, SceneObject

MATTE = "matte"
MIRROR = "mirror"

_HEADER = b"""
[scene]
title = "hard case"
features = ["precision"]

[camera]
position = [0, 0, -5]
look_at = [0, 0, 0]
fov = 40
width = 8
height = 8

[materials.matte]
color = [0.5, 0.5, 0.5]

[materials.mirror]
color = [0, 0, 0]
reflectivity = 1.0

[[lights]]
position = [0, 10, 0]
intensity = 1.0

[[objects]]
type = "sphere"
center = [0, 0, 0]
radius = 1.0
material = "matte"
"""


def scene_of(
    objects: Sequence[SceneObject], lights: Sequence[tuple[float, float, float]] = ((0, 10, 0),)
) -> tracer.Scene:
    """A scene holding exactly `objects` (materials `MATTE`, `MIRROR`), lit by `lights`."""
    base = tracer.parse_scene(Path("hard-case.toml"), _HEADER)
    return dataclasses.replace(
        base,
        objects=tuple(objects),
        lights=tuple(PointLight(tuple(map(float, p)), (1.0, 1.0, 1.0), 1.0) for p in lights),
    )
