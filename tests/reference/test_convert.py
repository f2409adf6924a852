"""scene_to_dict: the scene model's Mitsuba mapping, key by key."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from conftest import centre, make_scene

from reference.convert import material_dict, scene_to_dict, shape_kinds
from reference.render import render_reference
from tracer.scene import KIND_CODE, FiniteCylinder, Material, Mesh, Plane, Sphere, Triangle

COLOR, TINT = (0.8, 0.5, 0.3), (1.0, 0.5, 0.25)


def test_material_mapping():
    diffuse = material_dict(Material("d", COLOR))
    assert diffuse == {"type": "diffuse", "reflectance": {"type": "rgb", "value": list(COLOR)}}
    mirror = material_dict(Material("m", COLOR, 1.0, TINT))
    assert mirror["type"] == "conductor" and mirror["material"] == "none"
    assert mirror["specular_reflectance"]["value"] == list(TINT)
    blend = material_dict(Material("b", COLOR, 0.25, TINT))
    assert blend["type"] == "blendbsdf" and blend["weight"] == 0.25
    assert blend["bsdf_0"] == diffuse and blend["bsdf_1"] == mirror
    wrapped = material_dict(Material("t", COLOR, two_sided=True))
    assert wrapped == {"type": "twosided", "bsdf": diffuse}


def test_sensor_film_sampler(variant):
    spec = scene_to_dict(
        make_scene([Sphere((0, 0, 0), 1.0, "m")]), 16, seed=3, sampler="independent"
    )
    sensor = spec["sensor"]
    assert sensor["type"] == "perspective" and sensor["fov_axis"] == "x"
    assert sensor["near_clip"] <= 1e-3 and sensor["far_clip"] >= 1e6
    film = sensor["film"]
    assert (film["width"], film["height"], film["pixel_format"]) == (65, 49, "rgb")
    assert film["rfilter"] == {"type": "box"}
    assert sensor["sampler"] == {"type": "independent", "sample_count": 16, "seed": 3}
    assert not any(v.get("type") == "constant" for v in spec.values() if isinstance(v, dict))
    with pytest.raises(ValueError, match="sampler"):
        scene_to_dict(make_scene([Sphere((0, 0, 0), 1.0, "m")]), 16, sampler="sobol")


def test_shape_kinds_cover_every_shape(variant):
    import mitsuba as mi

    mesh = Mesh(Path("q.ply"), np.eye(3), np.array([[0, 1, 2]], dtype=np.int32), "m")
    objects = [
        Sphere((0, 0, 0), 1.0, "m"),
        FiniteCylinder((0, 0, 0), (0, 1, 0), 0.2, True, "m"),
        Triangle(((0, 0, 1), (1, 0, 1), (0, 1, 1)), "m"),
        Triangle(((0, 0, 2), (1, 0, 2), (0, 1, 2)), "m"),  # same material: one mesh
        Plane((0, 1, 0), 1.0, "m"),
        mesh,
    ]
    scene = make_scene(objects)
    kinds = shape_kinds(scene)
    loaded = {
        s.id() for s in mi.load_dict(scene_to_dict(scene, 1, integrator={"type": "path"})).shapes()
    }
    assert set(kinds) == loaded
    assert sorted(kinds.values()) == sorted(
        KIND_CODE[k]
        for k in ["sphere", "cylinder-finite", "cylinder-finite", "cylinder-finite", "triangle",
                  "plane", "mesh"]
    )  # fmt: skip


@pytest.mark.parametrize("end", [-1.0, 1.0])
def test_cylinder_caps_face_outward(variant, end):
    """Seen end-on from either side, the nearer cap is lit straight on."""
    from tracer.scene import PointLight

    eye = (0.0, 0.0, 5.0 * end)
    cyl = FiniteCylinder((0.0, 0.0, -1.0), (0.0, 0.0, 1.0), 0.5, True, "m")
    light = PointLight(eye, (1.0, 1.0, 1.0), 10.0)
    ref = render_reference(make_scene([cyl], (light,), position=eye, spp=4))
    # Light at the camera, 4 from the cap, straight on.
    np.testing.assert_allclose(centre(ref.image), np.multiply(COLOR, 10 / (np.pi * 16)), rtol=1e-4)
    assert centre(ref.kinds) == 1 << KIND_CODE["cylinder-finite"]
    open_ended = FiniteCylinder(cyl.p0, cyl.p1, cyl.radius, False, "m")
    ref = render_reference(make_scene([open_ended], (light,), position=eye, spp=4))
    assert np.all(centre(ref.image) == 0.0)  # straight through the open tube


def test_package_exports_its_api():
    import reference

    if not hasattr(reference, "__all__"):
        pytest.skip("reference/ imported as a namespace package: reinstall the editable build")
    assert all(hasattr(reference, name) for name in reference.__all__)
    assert "cached_reference" in reference.__all__ and "render_reference" in reference.__all__
