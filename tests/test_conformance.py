"""The conformance suite under pytest: one test per scene in scenes/, tracer against Mitsuba.

On failure the tracer's image, the reference and the Delta E map are written
to build/conformance-failures/ for a person to look at.
"""

from pathlib import Path

import numpy as np
import pytest

import tracer
from harness.conform import conform_scene

SCENES = sorted((Path(__file__).parents[1] / "scenes").glob("*.toml"))
FAILURES = Path(__file__).parents[1] / "build" / "conformance-failures"


def _write_failure_images(name: str, images: dict[str, np.ndarray]) -> Path:
    FAILURES.mkdir(parents=True, exist_ok=True)
    for key in ("tracer", "reference"):
        tracer.write_image(images[key], FAILURES / f"{name}.{key}.exr")
    de = np.clip(images["delta_e"] / 5.0, 0.0, 1.0)  # 5 Delta E units = white
    tracer.write_image(np.repeat(de[..., None], 3, axis=2), FAILURES / f"{name}.delta_e.png")
    return FAILURES


@pytest.mark.slow
@pytest.mark.parametrize("path", SCENES, ids=[p.stem for p in SCENES])
def test_scene_conforms(path):
    # The plain stratified render, then the adaptive one against the same cached
    # reference (in one test, so two workers never render one reference twice).
    scene = tracer.load_scene(path)
    for adaptive in (False, True):
        result = conform_scene(scene, keep_images=True, adaptive=adaptive)
        mode = "adaptive" if adaptive else "plain"
        if not result.passed:
            where = _write_failure_images(f"{path.stem}.{mode}", result.images)
            pytest.fail(
                f"{path.name} ({mode}): " + "; ".join(result.failures) + f" (images in {where})"
            )
        # A pass means something only if everything was judged: the whole image, each
        # feature the scene declares (`passed` alone holds for a feature never judged).
        assert result.error is None
        assert result.overall.pixels == scene.camera.width * scene.camera.height, mode
        assert list(result.verdicts) == list(scene.info.features), mode
