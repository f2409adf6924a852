"""Random valid scenes over the whole feature vocabulary, each declaring what its masks show.

`python -m harness.scenegen --seed S --count N --out DIR [--profile small|bench]`
writes scene-0000.toml ... (and their meshes) and DIR/scenes.json. Without
--seed it draws one and prints it first, so a measurement runs on scenes
nobody tuned and can still be reproduced. Scene i depends only on (seed, i,
profile): `--index I` writes it alone.

>>> from harness.scenegen import generate, generate_scene
>>> scene = generate_scene(seed=7, index=0, profile="small")  # doctest: +SKIP
>>> paths = generate(seed=7, count=10, profile="small", out="gen")  # doctest: +SKIP

Modules: `profiles` (the ranges), `draw` (the random scene), `meshes`,
`toml_text`, `features` (the rule per feature word and the probe), `scene`
(one scene, redrawn until of interest), `population` and `folder` (the output).
"""

from .population import draw_seed, generate
from .profiles import PROFILES, Profile
from .scene import GeneratedScene, generate_scene

__all__ = ["PROFILES", "GeneratedScene", "Profile", "draw_seed", "generate", "generate_scene"]
