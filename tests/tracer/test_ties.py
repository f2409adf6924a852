"""Ties at equal t go to the primitive first in the scene's order, on every path.

Two copies of one mesh, the second listed after the first: every ray that hits
one hits the other at exactly the same t, and the nearest hit must always be the
first copy's, whichever order the BVH's traversal meets the two (the rays come
from every side, so the near-child order differs from ray to ray).
"""

from __future__ import annotations

import numpy as np
import pytest

import tracer

COUNT = 400  # triangles per copy: a tree of many leaves


def _soup(rng: np.random.Generator) -> np.ndarray:
    centres = rng.uniform(-1, 1, (COUNT, 1, 3))
    return centres + rng.uniform(-0.15, 0.15, (COUNT, 3, 3))


def _write_obj(path, triangles: np.ndarray) -> None:
    lines = [f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in triangles.reshape(-1, 3)]
    lines += [f"f {3 * i + 1} {3 * i + 2} {3 * i + 3}" for i in range(len(triangles))]
    path.write_text("\n".join(lines) + "\n")


@pytest.mark.parametrize("numerics", ["robust", "tutorial"])
def test_a_tie_goes_to_the_first_copy_from_every_side(tmp_path, numerics):
    rng = np.random.default_rng(11)
    _write_obj(tmp_path / "soup.obj", _soup(rng))
    two_sided = {"color": [0.5, 0.5, 0.5], "two_sided": True}
    scene = tracer.load_dict(
        {
            "scene": {"title": "ties", "features": ["mesh", "point-light", "two-sided"]},
            "camera": {"position": [0, 0, -5], "look_at": [0, 0, 0], "fov": 40, "width": 8,
                       "height": 8},
            "materials": {"m": two_sided},
            "lights": [{"position": [0, 3, -4], "intensity": 10.0}],
            "objects": [
                {"type": "mesh", "file": "soup.obj", "material": "m"},
                {"type": "mesh", "file": "soup.obj", "material": "m"},
            ],
        },
        path=tmp_path / "ties.toml",
    )  # fmt: skip
    directions = rng.normal(size=(4000, 3))
    origins = -3.0 * directions / np.linalg.norm(directions, axis=1, keepdims=True)
    origins += rng.uniform(-0.5, 0.5, origins.shape)
    hits = tracer.intersect(scene, origins, directions, numerics=numerics)
    hit = hits.prim >= 0
    assert hit.sum() > 1000
    assert (hits.prim[hit] == 0).all(), f"{(hits.prim == 1).sum()} ties went to the second copy"
