"""Shared helpers for the reference tests: small scenes built in code."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from tracer.scene import (  # noqa: E402
    Camera,
    Material,
    PointLight,
    RenderSettings,
    Scene,
    SceneInfo,
)

# Small images keep the suite fast; odd sizes put a pixel exactly on the axis.
WIDTH, HEIGHT = 65, 49
# A white light at the camera: lights the sphere's visible side head-on.
CAMERA_LIGHT = PointLight((0.0, 0.0, -5.0), (1.0, 1.0, 1.0), 10.0)


def make_scene(
    objects,
    lights=(CAMERA_LIGHT,),
    materials=None,
    *,
    position=(0.0, 0.0, -5.0),
    look_at=(0.0, 0.0, 0.0),
    up=(0.0, 1.0, 0.0),
    fov=40.0,
    width=WIDTH,
    height=HEIGHT,
    spp=4,
    max_depth=4,
    background=(0.0, 0.0, 0.0),
    falloff="inverse-square",
    source=b"test scene",
) -> Scene:
    """A `Scene` with a default camera at (0, 0, -5) looking at the origin."""
    if materials is None:
        materials = {"m": Material("m", (0.8, 0.5, 0.3))}
    return Scene(
        path=Path("x.toml"),
        source=source,
        info=SceneInfo(title="test", features=()),
        camera=Camera(position, look_at, up, fov, width, height),
        render=RenderSettings(spp, max_depth, background, falloff),
        materials=dict(materials),
        lights=tuple(lights),
        objects=tuple(objects),
    )


@pytest.fixture(scope="session")
def variant() -> str:
    """The variant every reference test renders in (llvm where it works)."""
    from reference.variant import choose_variant

    return choose_variant()


def project(scene: Scene, point) -> tuple[int, int]:
    """(row, col) of the pixel showing `point`, for a camera on -z looking along +z.

    Mitsuba's look_at puts world +x on the left of the image and +y at the top.
    """
    import math

    cam = scene.camera
    depth = point[2] - cam.position[2]
    scale = (cam.width / 2) / math.tan(math.radians(cam.fov) / 2)
    col = cam.width / 2 - scale * (point[0] - cam.position[0]) / depth
    row = cam.height / 2 - scale * (point[1] - cam.position[1]) / depth
    return int(row), int(col)


def centre(image):
    """The centre pixel of an odd-sized image."""
    return image[image.shape[0] // 2, image.shape[1] // 2]
