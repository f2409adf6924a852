"""The speed targets' scenes are what their docstring says (the figures themselves
are printed by `python -m harness.speed_targets`, never asserted)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

import tracer
from harness import speed_targets as st
from tracer.scene import Sphere


def test_eight_spheres_is_camera_rays_and_one_light():
    scene = tracer.load_scene(st.eight_spheres())
    assert sum(isinstance(o, Sphere) for o in scene.objects) == len(scene.objects) == 8
    assert (scene.camera.width, scene.camera.height) == (1920, 1080)
    assert scene.render.max_depth == 1 and len(scene.lights) == 1


def test_a_crowd_keeps_its_coverage_and_its_file_is_the_same_scene(tmp_path: Path):
    small, big = (tracer.load_dict(st.crowd_spec(n, 64, 36)) for n in (10, 1000))
    area = [sum(o.radius**2 for o in s.objects if isinstance(o, Sphere)) for s in (small, big)]
    assert np.isclose(area[0], area[1])
    assert len(big.lights) == 4 and sum(o.material == "mirror" for o in big.objects) == 100
    path = tmp_path / "crowd.toml"
    path.write_text(st._toml(st.crowd_spec(1000, 64, 36)))
    assert tracer.load_scene(path).objects == big.objects


def test_the_scaling_rows_name_each_count():
    rows = st.scaling([10, 20], repeats=1)
    assert [r["spheres"] for r in rows] == [10, 20]
    assert all(r["ns_per_sample"] > 0 for r in rows)
