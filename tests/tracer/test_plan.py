"""The plan: specialisations are taken only where they cannot change the image."""

from pathlib import Path

import numpy as np
import pytest

import tracer

SCENES = Path(__file__).parents[2] / "scenes"


def test_a_lone_convex_object_needs_no_shadow_rays_and_the_image_is_unchanged():
    scene = tracer.load_scene(SCENES / "sphere-one-light.toml")
    plan = tracer.make_plan(scene)
    assert not plan.shadow_rays and "cannot shadow itself" in plan.shadow_reason
    fast = tracer.render(scene, spp=4)
    full = tracer.render(scene, spp=4, specialise=False)
    assert fast.image.tobytes() == full.image.tobytes()
    assert fast.rays < full.rays


def test_several_objects_or_a_two_sided_one_keep_shadow_rays():
    assert tracer.make_plan(tracer.load_scene(SCENES / "multi-light-coloured.toml")).shadow_rays
    import dataclasses

    scene = tracer.load_scene(SCENES / "sphere-one-light.toml")
    m = scene.materials["red"]
    two = dataclasses.replace(scene, materials={"red": dataclasses.replace(m, two_sided=True)})
    assert tracer.make_plan(two).shadow_rays


def test_explain_names_every_choice():
    scene = tracer.load_scene(SCENES / "mirror-sphere.toml")
    lines = tracer.explain(tracer.make_plan(scene), adaptive=True, numerics="robust", threads=2)
    text = "\n".join(lines)
    for words in (
        "double",
        "shadow rays: traced",
        "reflected rays: traced",
        "adaptive",
        "threads: 2",
    ):
        assert words in text


def test_no_reflective_material_means_no_reflected_rays():
    scene = tracer.load_scene(SCENES / "shadows-every-kind.toml")
    plan = tracer.make_plan(scene)
    assert not plan.reflection
    assert not tracer.render(scene, spp=1).reflected.any()
    assert np.isfinite(tracer.render(scene, spp=1).image).all()


def _masks(result) -> bytes:
    return b"".join(
        np.ascontiguousarray(a).tobytes()
        for a in (result.image, result.object, result.kinds, result.shadowed, result.reflected)
    )


def test_direction_grids_leave_every_scene_the_same_bytes():
    # Camera and shadow rays test only the bounded primitives in their direction
    # (the core's direction_grid.h); a primitive left out must be one no ray of the
    # cell could hit, so every image and mask is unchanged, the hard cases (far
    # from the origin, tiny far spheres, an occluder near its light) included. At 9
    # spp a pixel's camera rays share one lookup, its corners' (render.cpp's
    # pixel_cell), which must hold for every ray between them.
    # Camera rays reflected off a mirror plane test only what lies in their
    # direction from the camera's image (mirror_grid.h), as rays passing near it.
    paths = sorted(SCENES.glob("*.toml")) + sorted((SCENES / "bench").glob("*.toml"))
    gridded = mirrored = 0
    for path in paths:
        scene = tracer.load_scene(path)
        plan = tracer.make_plan(scene)
        gridded += plan.direction_grids
        mirrored += plan.mirror_planes > 0
        for spp in (1, 9):
            listed = tracer.render(scene, spp=spp, threads=2)
            full = tracer.render(scene, spp=spp, threads=2, specialise=False)
            assert _masks(listed) == _masks(full), (path.name, spp)
    assert gridded >= 20  # the scenes with spheres, cylinders or triangles
    assert mirrored >= 3  # those with a reflective plane as well


def test_direction_grids_are_explained_and_stay_off_where_they_cannot_hold():
    scene = tracer.load_scene(SCENES / "shadows-every-kind.toml")
    plan = tracer.make_plan(scene)
    assert plan.direction_grids
    line = next(x for x in tracer.explain(plan, False, "robust", None) if "direction" in x)
    assert "test only what lies in their direction" in line
    showcase = tracer.make_plan(tracer.load_scene(SCENES / "bench" / "showcase-640.toml"))
    assert showcase.mirror_planes == 1
    lines = tracer.explain(showcase, False, "robust", None)
    assert any("off 1 mirror plane" in x for x in lines if x.startswith("direction grids"))
    tutorial = tracer.explain(plan, False, "tutorial", None)
    assert any("direction grids: none, the tutorial" in x for x in tutorial)
    assert not tracer.make_plan(tracer.load_scene(SCENES / "plane-floor.toml")).direction_grids
    assert not tracer.make_plan(scene, specialise=False).direction_grids


def test_specialisations_turn_off_one_at_a_time_by_name():
    scene = tracer.load_scene(SCENES / "sphere-one-light.toml")
    others = set(tracer.plan.SPECIALISATIONS) - {"direction-grids"}
    plan = tracer.make_plan(scene, specialise=others)
    assert not plan.direction_grids and not plan.shadow_rays
    assert tracer.make_plan(scene, specialise={"direction-grids"}).shadow_rays
    with pytest.raises(ValueError, match="unknown specialisation 'bvh'"):
        tracer.make_plan(scene, specialise={"bvh"})
