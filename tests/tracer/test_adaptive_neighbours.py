"""Adaptive sampling keeps a pilot's quadrature only where no neighbour's pilot split.

A pixel beside one whose five pilot samples disagreed (a soft edge is one) may hide
a feature thinner than the pilot's spacing: render.cpp's judge_pilot verifies it, so
no "kept" pixel touches a "soft-edge" one, at the image's borders included.
"""

import numpy as np
import pytest

import tracer
from harness.digests.grid import REDUCED_SIDE, reduced, suite_scenes

DECISION = {name: code for code, name in enumerate(tracer.DECISIONS)}


def _beside(mask: np.ndarray) -> np.ndarray:
    """Pixels with `mask` set on one of their eight neighbours (or themselves)."""
    h, w = mask.shape
    padded = np.pad(mask, 1)
    out = np.zeros_like(mask)
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            out |= padded[1 + dy : 1 + dy + h, 1 + dx : 1 + dx + w]
    return out


@pytest.mark.parametrize("path", suite_scenes(), ids=lambda p: p.name)
def test_no_kept_pixel_touches_a_soft_edge(path):
    scene = reduced(tracer.load_scene(path), REDUCED_SIDE)
    for numerics in ("robust", "robust-epsilon"):
        for spp in (9, 25):
            decision = tracer.render(scene, spp=spp, adaptive=True, numerics=numerics).decision
            kept = decision == DECISION["kept"]
            near_soft = _beside(decision == DECISION["soft-edge"])
            assert not (kept & near_soft).any(), f"{numerics}, {spp} spp"
