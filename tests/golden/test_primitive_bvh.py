"""The kinds' BVHs (tracer/src/primitive_bvh.h) change no byte: a scene renders the
same with its spheres and finite cylinders in BVHs as in the kinds' loops, on every
suite scene and numerics mode with a BVH forced on every kind, on generated scenes,
and on a crowd of spheres and cylinders with exact ties."""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import pytest

import tracer
from harness.digests.digest import pixels_differing
from harness.digests.grid import REDUCED_SIDE, reduced, suite_scenes
from harness.scenegen.scene import generate_scene
from tracer import plan
from tracer.core_scene import build_core_scene

SUITE = suite_scenes()
# Everything but the kinds' BVHs.
WITHOUT = tuple(s for s in plan.SPECIALISATIONS if s != "primitive-bvh")
# A fixed population: the test must give one answer (measuring runs draw theirs).
GENERATED_SEED, GENERATED_COUNT = 20261224, 8


def _same_bytes(scene: tracer.Scene, **kwargs) -> None:
    for numerics in tracer.NUMERICS:
        for spp, adaptive in ((1, False), (9, False), (9, True)):
            a = tracer.render(scene, spp=spp, numerics=numerics, adaptive=adaptive, **kwargs)
            b = tracer.render(
                scene, spp=spp, numerics=numerics, adaptive=adaptive, specialise=WITHOUT, **kwargs
            )
            names, pixels = pixels_differing(a, b)
            assert not names, f"{numerics}, {spp} spp: {names} differ in {pixels} pixels"


@pytest.fixture
def every_kind_in_a_bvh(monkeypatch):
    monkeypatch.setattr(plan, "PRIMITIVE_BVH_MIN", 1)


@pytest.mark.parametrize("path", SUITE, ids=lambda p: p.name)
def test_a_bvh_on_every_kind_keeps_the_suites_bytes(path, every_kind_in_a_bvh):
    _same_bytes(reduced(tracer.load_scene(path), REDUCED_SIDE))


@pytest.mark.parametrize("index", range(GENERATED_COUNT))
def test_a_bvh_on_every_kind_keeps_generated_scenes_bytes(index, every_kind_in_a_bvh):
    made = generate_scene(GENERATED_SEED, index)
    with tempfile.TemporaryDirectory() as tmp:
        for name, data in made.meshes.items():
            (Path(tmp) / name).write_bytes(data)
        path = Path(tmp) / f"{made.name}.toml"
        path.write_text(made.toml)
        scene = tracer.load_scene(path)
    _same_bytes(reduced(scene, 48))


def _crowd(spheres: int, cylinders: int, seed: int = 3) -> dict:
    """Spheres and cylinders over a mirror floor; every tenth sphere has a twin of
    another material at the same place, so rays meet ties at exactly equal t."""
    rng = np.random.default_rng(seed)
    objects: list[dict] = [{"type": "plane", "normal": [0, 1, 0], "d": 0.0, "material": "floor"}]
    for i in range(spheres):
        c = [float(rng.uniform(-6, 6)), float(rng.uniform(0.2, 3)), float(rng.uniform(-2, 8))]
        r = float(rng.uniform(0.1, 0.6))
        objects.append({"type": "sphere", "center": c, "radius": r, "material": f"m{i % 3}"})
        if i % 10 == 0:
            objects.append({"type": "sphere", "center": c, "radius": r, "material": "twin"})
    for i in range(cylinders):
        p0 = [float(v) for v in rng.uniform([-6, 0, -2], [6, 3, 8])]
        p1 = [float(v) for v in np.add(p0, rng.normal(0, 1, 3))]
        objects.append(
            {
                "type": "cylinder",
                "p0": p0,
                "p1": p1,
                "radius": float(rng.uniform(0.05, 0.3)),
                "caps": bool(i % 2),
                "material": f"m{i % 3}",
            }
        )
    return {
        "scene": {"title": "crowd", "features": ["sphere", "cylinder-finite", "plane"]},
        "camera": {
            "position": [0, 4, -9],
            "look_at": [0, 1, 2],
            "fov": 55,
            "width": 64,
            "height": 48,
        },
        "render": {"spp": 4, "max_depth": 4},
        "materials": {
            "floor": {"color": [0.6, 0.6, 0.6], "reflectivity": 0.5},
            "m0": {"color": [0.8, 0.3, 0.2]},
            "m1": {"color": [0.2, 0.7, 0.3], "reflectivity": 0.3},
            "m2": {"color": [0, 0, 0], "reflectivity": 1.0},
            "twin": {"color": [0.1, 0.2, 0.9]},
        },
        "lights": [
            {"position": [-4, 6, -3], "color": [1, 0.9, 0.8], "intensity": 60.0},
            {"position": [5, 5, 1], "color": [0.7, 0.8, 1], "intensity": 40.0},
        ],
        "objects": objects,
    }


def test_a_crowd_with_ties_renders_the_same_through_the_bvhs():
    scene = tracer.load_dict(_crowd(300, 60))
    stats = tracer._core.stats(build_core_scene(scene))
    assert stats["sphere_bvh_nodes"] > 1 and stats["cylinder_bvh_nodes"] > 1
    _same_bytes(scene)
    # A tie goes to the first of the pair: no pixel sees a twin, though twins are in view.
    twins = [i for i, o in enumerate(scene.objects) if o.material == "twin"]
    seen = np.unique(tracer.render(scene, spp=1).object)
    assert not set(twins) & set(seen.tolist())
    assert len(set(twins) - {i + 1 for i in seen.tolist()}) < len(twins)  # their firsts are


def test_the_plan_builds_bvhs_only_where_the_tests_fit_the_boxes():
    scene = tracer.load_dict(_crowd(40, 0))
    built = tracer._core.stats(build_core_scene(scene))
    assert built["sphere_bvh_nodes"] > 1 and built["cylinder_bvh_nodes"] == 0
    for numerics in ("tutorial", "tutorial-skip-self"):
        stats = tracer._core.stats(build_core_scene(scene, numerics=numerics))
        assert stats["sphere_bvh_nodes"] == 0, numerics
    off = tracer._core.stats(build_core_scene(scene, specialise=WITHOUT))
    assert off["sphere_bvh_nodes"] == 0
    spec = _crowd(plan.PRIMITIVE_BVH_MIN, 0)
    spec["objects"] = spec["objects"][: plan.PRIMITIVE_BVH_MIN]  # the plane and one short
    few = tracer.load_dict(spec)
    assert tracer._core.stats(build_core_scene(few))["sphere_bvh_nodes"] == 0
    spec["objects"] = _crowd(plan.PRIMITIVE_BVH_MIN, 0)["objects"][: plan.PRIMITIVE_BVH_MIN + 1]
    enough = tracer.load_dict(spec)
    assert tracer._core.stats(build_core_scene(enough))["sphere_bvh_nodes"] > 0


def test_a_crowd_renders_the_same_with_no_grid_and_no_bvh():
    # Over 64 primitives (the grids' old bound), grids and BVHs together against neither.
    scene = tracer.load_dict(_crowd(300, 60))
    assert tracer.make_plan(scene).direction_grids
    for numerics in ("robust", "robust-epsilon"):
        fast = tracer.render(scene, spp=9, numerics=numerics)
        plain = tracer.render(scene, spp=9, numerics=numerics, specialise=False)
        names, pixels = pixels_differing(fast, plain)
        assert not names, f"{numerics}: {names} differ in {pixels} pixels"
