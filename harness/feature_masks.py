"""Per-feature pixel masks: where each feature a scene declares shows in an image.

Both renderers report, per pixel, the primitive kinds first hit, the lights
shadowed at the first hit, and whether a reflected ray was taken. A feature's
mask is the union of both renderers' masks, so a tracer that loses a feature
cannot also empty its mask. Features with no mask of their own (lights, the
camera, two-sidedness, precision) are judged over the whole image.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from tracer.scene import KIND_CODE

REFLECTION_FEATURES = ("reflection", "blend", "interreflection")
SHADOW_FEATURES = ("shadow",)


class Masks(Protocol):
    kinds: np.ndarray  # uint8 (H, W), bit per primitive kind
    shadowed: np.ndarray  # uint32 (H, W), bit per light
    reflected: np.ndarray  # bool (H, W)


def has_own_mask(feature: str) -> bool:
    return feature in KIND_CODE or feature in REFLECTION_FEATURES or feature in SHADOW_FEATURES


def feature_mask(feature: str, masks: Masks) -> np.ndarray:
    """The pixels of one renderer where `feature` shows; all pixels for global features."""
    if feature in KIND_CODE:
        return (masks.kinds & (1 << KIND_CODE[feature])) != 0
    if feature in SHADOW_FEATURES:
        return masks.shadowed != 0
    if feature in REFLECTION_FEATURES:
        return np.asarray(masks.reflected, dtype=bool)
    return np.ones(masks.kinds.shape, dtype=bool)
