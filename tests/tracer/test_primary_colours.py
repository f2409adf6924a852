"""Surfaces of one pure primary colour are lit, seen directly and in a mirror.

The integrator traces no shadow rays past the first hit on a surface that shows
no direct light (`Material::shows_direct_light`: black, or a perfect mirror). A
surface with only one channel non-zero does show it; this pins that test channel
by channel, where the suite's materials (every channel non-zero) cannot.
"""

from __future__ import annotations

import numpy as np
import pytest

import tracer

PRIMARIES = {"red": [1.0, 0.0, 0.0], "green": [0.0, 1.0, 0.0], "blue": [0.0, 0.0, 1.0]}
# Share of a sphere's directly seen light its reflection in a perfect floor mirror
# must carry at least: about as large on the image, the same light (about 1 in fact).
MIN_REFLECTED_SHARE = 0.2


def _scene(colour: str, mirror: bool) -> tracer.Scene:
    objects = [{"type": "sphere", "center": [0, 1, 0], "radius": 0.8, "material": "primary"}]
    if mirror:
        objects.append({"type": "plane", "normal": [0, 1, 0], "d": 0.0, "material": "mirror"})
    return tracer.load_dict(
        {
            "scene": {"title": colour, "features": ["sphere", "plane", "point-light"]},
            "camera": {
                "position": [0, 1.5, -6],
                "look_at": [0, 0.3, 0],
                "fov": 45,
                "width": 48,
                "height": 48,
            },
            "render": {"spp": 4, "max_depth": 2},
            "materials": {
                "primary": {"color": PRIMARIES[colour]},
                "mirror": {"color": [0, 0, 0], "reflectivity": 1.0, "mirror_color": [1, 1, 1]},
            },
            "lights": [{"position": [2, 5, -4], "intensity": 60.0}],
            "objects": objects,
        }
    )


@pytest.mark.parametrize("colour", PRIMARIES)
def test_a_primary_coloured_sphere_is_lit_in_a_mirror(colour):
    channel = list(PRIMARIES).index(colour)
    direct = tracer.render(_scene(colour, mirror=False)).image.astype(np.float64)
    both = tracer.render(_scene(colour, mirror=True)).image.astype(np.float64)
    seen = direct[..., channel].sum()
    reflected = (both - direct)[..., channel].sum()
    assert seen > 1.0, f"{colour}: the sphere itself is dark ({seen:.3f})"
    assert reflected > MIN_REFLECTED_SHARE * seen, (
        f"{colour}: its reflection carries {reflected:.3f}, the sphere {seen:.3f}"
    )
    others = [c for c in range(3) if c != channel]
    assert np.abs(both[..., others]).max() == 0.0, "light of another channel appeared"


def _two_mirrors(colour: list[float]) -> tracer.Scene:
    mirror = {"color": colour, "reflectivity": 1.0, "mirror_color": [0.9, 0.9, 0.9]}
    return tracer.load_dict(
        {
            "scene": {"title": "mirrors", "features": ["sphere", "point-light", "reflection"]},
            "camera": {"position": [0, 0, -6], "look_at": [0, 0, 0], "fov": 40, "width": 32,
                       "height": 32},
            "render": {"spp": 4, "max_depth": 6},
            "materials": {"mirror": mirror},
            "lights": [{"position": [0, 4, -4], "intensity": 30.0}],
            "objects": [
                {"type": "sphere", "center": [-1.1, 0, 0], "radius": 1.0, "material": "mirror"},
                {"type": "sphere", "center": [1.1, 0, 0], "radius": 1.0, "material": "mirror"},
            ],
        }
    )  # fmt: skip


def test_a_perfect_mirror_of_any_colour_casts_no_shadow_rays_past_the_first_hit():
    """A perfect mirror (k = 1) shows no direct light whatever its colour: past the first
    hit, where no mask records them, its shadow rays are not traced, so a coloured one
    costs exactly the rays of a black one, and gives the same image."""
    black = tracer.render(_two_mirrors([0.0, 0.0, 0.0]))
    coloured = tracer.render(_two_mirrors([0.8, 0.3, 0.1]))
    assert coloured.rays == black.rays
    assert np.array_equal(coloured.image, black.image)
