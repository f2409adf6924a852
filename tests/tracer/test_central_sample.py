"""The object buffer holds what the pixel's central stratum saw, for every spp.

`RenderResult.object` documents "the object hit by the pixel's central sample":
stratum (n / 2, n / 2) of the pixel's n x n strata, the one whose corner is the
pixel's centre. A triangle edge placed on the film exactly at a stratum boundary
next to that stratum decides it: on one side of the central column the triangle
must be seen, one stratum further it must not. Tested on columns and on rows.
"""

from __future__ import annotations

import numpy as np
import pytest

import tracer

SIZE = 8  # pixels across; the edge runs through pixel column (or row) EDGE_PIXEL
EDGE_PIXEL = 4
DISTANCE = 5.0  # camera at z = -5 looking at the triangle's plane z = 0, fov 90


def _scene(edge: float, vertical: bool) -> tracer.Scene:
    """A triangle covering the film beyond `edge` (film x, or film y when not `vertical`).

    With fov 90 a point (x, y, 0) lands at film x = W / 2 (1 - x / 5) (+x on the
    image's left), film y = H / 2 (1 - y / 5).
    """
    at = DISTANCE * (1.0 - 2.0 * edge / SIZE)  # world coordinate of the edge
    far = -40.0  # the triangle's far corner, beyond the film's right (bottom) side
    if vertical:
        corners = [[at, 40.0, 0.0], [at, -40.0, 0.0], [far, 0.0, 0.0]]
    else:
        corners = [[-40.0, at, 0.0], [40.0, at, 0.0], [0.0, far, 0.0]]
    return tracer.load_dict(
        {
            "scene": {"title": "edge", "features": ["triangle", "point-light"]},
            "camera": {
                "position": [0, 0, -DISTANCE],
                "look_at": [0, 0, 0],
                "fov": 90,
                "width": SIZE,
                "height": SIZE,
            },
            "render": {"spp": 16},
            "materials": {"grey": {"color": [0.5, 0.5, 0.5]}},
            "lights": [{"position": [0, 0, -4], "intensity": 10.0}],
            "objects": [{"type": "triangle", "vertices": corners, "material": "grey"}],
        }
    )


def _edge_column(scene: tracer.Scene, spp: int, vertical: bool) -> np.ndarray:
    obj = tracer.render(scene, spp=spp).object
    return obj[:, EDGE_PIXEL] if vertical else obj[EDGE_PIXEL, :]


@pytest.mark.parametrize("vertical", [True, False], ids=["column", "row"])
@pytest.mark.parametrize("spp", [4, 16, 64, 256])
def test_the_object_buffer_follows_the_central_stratum(spp, vertical):
    n = round(spp**0.5)
    centre = EDGE_PIXEL + 0.5  # the central stratum spans [centre, centre + 1 / n)
    seen = _edge_column(_scene(centre, vertical), spp, vertical)
    assert (seen == 0).all(), f"edge at the central stratum's near side: {seen}"
    beyond = _edge_column(_scene(centre + 1.0 / n, vertical), spp, vertical)
    assert (beyond == -1).all(), f"edge at the central stratum's far side: {beyond}"


def test_the_triangle_faces_the_camera_and_covers_its_side():
    obj = tracer.render(_scene(EDGE_PIXEL + 0.5, True), spp=1).object
    assert (obj[:, EDGE_PIXEL + 1 :] == 0).all() and (obj[:, :EDGE_PIXEL] == -1).all()
