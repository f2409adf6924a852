"""A scene moved away from the origin: the same image in exact arithmetic, other rounding.

`translated(scene, offset)` adds `offset` to every coordinate (camera, lights,
every primitive; a plane n . x + d = 0 becomes n . x + d - offset (n_x + n_y + n_z)
= 0). The model's image does not change, so any renderer whose image does
shows the error of its own numerics there: Mitsuba's float32 ray offset of
(1 + |p|) 1500 2^-24 grows to 0.3 units at 2000 from the origin and moves contact
shadows. The copy's `source` gets a line naming the offset, so caches keyed on
it (the Mitsuba reference cache) keep the two apart.

Examples
--------
>>> far = translated(tracer.load_scene("scenes/plane-shadow.toml"), 2000.0)  # doctest: +SKIP
>>> far.camera.position  # doctest: +SKIP
(2000.0, 2002.0, 1994.0)
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from tracer.scene import (
    FiniteCylinder,
    InfiniteCylinder,
    Mesh,
    Plane,
    Scene,
    SceneObject,
    Sphere,
    Triangle,
    Vec3,
)


def _moved(v: Vec3, offset: float) -> Vec3:
    return tuple(float(c) + offset for c in v)


def _translated_object(obj: SceneObject, offset: float) -> SceneObject:
    if isinstance(obj, Sphere | InfiniteCylinder):
        return replace(obj, center=_moved(obj.center, offset))
    if isinstance(obj, Plane):
        return replace(obj, d=float(obj.d - offset * sum(obj.normal)))
    if isinstance(obj, FiniteCylinder):
        return replace(obj, p0=_moved(obj.p0, offset), p1=_moved(obj.p1, offset))
    if isinstance(obj, Triangle):
        return replace(obj, vertices=tuple(_moved(v, offset) for v in obj.vertices))
    if isinstance(obj, Mesh):
        return replace(obj, vertices=np.asarray(obj.vertices, np.float64) + offset)
    raise TypeError(f"unknown object {type(obj).__name__}")


def translated(scene: Scene, offset: float) -> Scene:
    """`scene` with `offset` added to every coordinate of its camera, lights and objects."""
    if offset == 0.0:
        return scene
    cam = scene.camera
    return replace(
        scene,
        source=scene.source + f"\n# translated by {offset!r} on every axis\n".encode(),
        camera=replace(
            cam, position=_moved(cam.position, offset), look_at=_moved(cam.look_at, offset)
        ),
        lights=tuple(replace(li, position=_moved(li.position, offset)) for li in scene.lights),
        objects=tuple(_translated_object(o, offset) for o in scene.objects),
    )
