"""Features a scene's masks show that the scene does not declare (`tracer validate`'s warning).

A cheap probe render (1 spp, at most PROBE_PIXELS, `harness.scenegen.features.probe`)
decides the feature words the scene generator would declare for the scene
(`decide_features`, the same rules and thresholds); those with a mask of their own
(a primitive kind, shadow, reflection, blend, interreflection) that the scene leaves
out are undeclared: conformance never judges those pixels apart, so a fault there
would pass unseen. Words without a mask of their own (lights, the camera,
precision, two-sidedness) are a matter of intent and are not warned about.
"""

from __future__ import annotations

from tracer.scene import Scene

from .feature_masks import has_own_mask
from .scenegen.features import decide_features, probe

# Pixels the probe renders at most (a larger image is probed at the same aspect,
# smaller): 160 x 120, the scene generator's `small` profile. A suite scene of
# 320 x 240 then probes in tens of milliseconds; a mask counted at the reduced size
# undercounts thin features, so the warning errs towards silence.
PROBE_PIXELS = 160 * 120


def undeclared_features(scene: Scene) -> list[str]:
    """The mask-bearing feature words `scene`'s probe shows and it does not declare,
    in `tracer.FEATURES` order."""
    shown = decide_features(scene, probe(scene, PROBE_PIXELS))
    declared = set(scene.info.features)
    return [w for w in shown if has_own_mask(w) and w not in declared]
