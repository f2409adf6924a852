"""One generated scene from (seed, index, profile): draw, validate, probe, declare, or redraw.

A candidate is written to a temporary folder, loaded by `tracer.parse_scene`
(the project's validator), checked against the degeneracy bounds, probed
(`features.probe`) and given the feature words its probe shows. A candidate
that is degenerate, shows nothing of interest, is mostly background or mostly
black is redrawn from the next attempt's seed; attempts are part of the seed,
so the scene is still a pure function of (seed, index, profile).
"""

from __future__ import annotations

import tempfile
import warnings
import zlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import tracer
from harness.meshgen import obj_text
from tracer.scene import PRIMITIVE_KINDS, Scene

from . import features as rules
from .draw import SceneSpec, draw_scene
from .folder import SCENE_PREFIX
from .meshes import min_triangle_area, ply_bytes
from .profiles import PROFILES, Profile
from .toml_text import scene_toml

# "Not degenerate", against the scene's size (features.scene_size): a radius at
# least 1e-3 of it (below that a sphere is a few pixels at 1080p), and every
# triangle's area above 1e-6 of its square (the bound; a 1,000-pixel-wide
# view of the scene then gives each triangle about a pixel).
MIN_RADIUS_OF_SIZE = 1e-3
MIN_AREA_OF_SIZE_SQUARED = 1e-6
# Of interest: at least this share of pixels hit an object, and at least this
# share is brighter than black (the rest may be shadow, back faces, background).
MIN_CONTENT_FRACTION = 0.3
MIN_LIT_FRACTION = 0.2
# Redraws before giving up on an index; in practice two or three suffice.
MAX_ATTEMPTS = 64
# The primitive words; a scene of interest declares at least one.
_KIND_WORDS = set(PRIMITIVE_KINDS)


@dataclass(frozen=True)
class GeneratedScene:
    """A scene's files and what it declares.

    Attributes
    ----------
    name : the scene's file stem, ``scene-0007``.
    toml : the scene file's text.
    meshes : file name -> bytes of each mesh the scene names (OBJ or PLY, beside it).
    features : the declared feature words, in `tracer.FEATURES` order.
    record : the scene's entry in the manifest (counts, size, spp, ...).
    """

    name: str
    toml: str
    meshes: dict[str, bytes]
    features: tuple[str, ...]
    record: dict = field(default_factory=dict)


def scene_name(index: int) -> str:
    return f"{SCENE_PREFIX}{index:04d}"


def _rng(seed: int, index: int, profile: Profile, attempt: int) -> np.random.Generator:
    code = zlib.crc32(profile.name.encode())
    return np.random.default_rng(np.random.SeedSequence([seed, code, index, attempt]))


def generate_scene(seed: int, index: int, profile: str = "small") -> GeneratedScene:
    """Scene `index` of the population (`seed`, `profile`): the same bytes on every call.

    Parameters
    ----------
    seed : the population's seed, an integer >= 0.
    index : the scene's number in the population, >= 0.
    profile : "small" or "bench" (`harness.scenegen.profiles`).

    Examples
    --------
    >>> scene = generate_scene(7, 0)  # doctest: +SKIP
    >>> scene.features
    ('sphere', 'plane', 'point-light', 'shadow')
    """
    prof = PROFILES[profile]
    name = scene_name(index)
    with tempfile.TemporaryDirectory(prefix="scenegen-") as tmp:
        for attempt in range(MAX_ATTEMPTS):
            spec = draw_scene(_rng(seed, index, prof, attempt), prof, name)
            made = _try(Path(tmp), spec, seed, index, prof, attempt)
            if made is not None:
                return made
    raise RuntimeError(f"scene {index} of seed {seed}: nothing of interest in {MAX_ATTEMPTS} draws")


def _try(
    tmp: Path, spec: SceneSpec, seed: int, index: int, prof: Profile, attempt: int
) -> GeneratedScene | None:
    name = scene_name(index)
    meshes = {k: _mesh_bytes(k, v, f) for k, (v, f) in spec.meshes.items()}
    for file, data in meshes.items():
        (tmp / file).write_bytes(data)
    title = f"Generated {prof.name} scene {index} of seed {seed}"
    description = (
        f"python -m harness.scenegen --seed {seed} --profile {prof.name} --index {index} "
        f"--out DIR (draw {attempt} of this index)"
    )
    path = tmp / f"{name}.toml"
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # a dropped mesh triangle is a redraw
            scene = tracer.parse_scene(path, scene_toml(spec, title, ["point-light"], "").encode())
    except (tracer.SceneError, UserWarning):
        return None
    if _degenerate(scene):
        return None
    pr = rules.probe(scene, prof.probe_pixels)
    words = rules.decide_features(scene, pr)
    if not _of_interest(words, pr):
        return None
    text = scene_toml(spec, title, words, description)
    record = _record(scene, name, index, attempt, words, meshes)
    return GeneratedScene(name, text, meshes, tuple(words), record)


def _mesh_bytes(name: str, vertices: np.ndarray, faces: np.ndarray) -> bytes:
    if name.endswith(".obj"):
        return obj_text(vertices, faces).encode()
    return ply_bytes(vertices, faces)


def _degenerate(scene: Scene) -> bool:
    size = rules.scene_size(scene)
    for body in scene.objects:
        if hasattr(body, "radius") and body.radius < MIN_RADIUS_OF_SIZE * size:
            return True
        if body.kind == "triangle":
            v = np.asarray(body.vertices)
            area = 0.5 * np.linalg.norm(np.cross(v[1] - v[0], v[2] - v[0]))
            if area <= MIN_AREA_OF_SIZE_SQUARED * size * size:
                return True
        if body.kind == "mesh":
            if min_triangle_area(body.vertices, body.faces) <= MIN_AREA_OF_SIZE_SQUARED * size**2:
                return True
    return False


def _of_interest(words: list[str], pr: rules.Probe) -> bool:
    return (
        bool(_KIND_WORDS & set(words))
        and "point-light" in words
        and rules.content_fraction(pr) >= MIN_CONTENT_FRACTION
        and rules.lit_fraction(pr) >= MIN_LIT_FRACTION
    )


def _record(
    scene: Scene, name: str, index: int, attempt: int, words: list[str], meshes: dict
) -> dict:
    kinds = {k: 0 for k in PRIMITIVE_KINDS}
    for body in scene.objects:
        kinds[body.kind] += 1
    return {
        "file": f"{name}.toml",
        "index": index,
        "draw": attempt,
        "features": words,
        "primitives": kinds,
        "triangles": int(sum(len(b.faces) for b in scene.objects if b.kind == "mesh")),
        "lights": len(scene.lights),
        "max_depth": scene.render.max_depth,
        "size": [scene.camera.width, scene.camera.height],
        "spp": scene.render.spp,
        "meshes": sorted(meshes),
    }
