"""What Mitsuba 3 itself reads from the hand-written XML test files, against the
tracer's import of the same files: camera, film, emitters and shape bounds."""

from __future__ import annotations

import warnings
from pathlib import Path

import mitsuba as mi
import numpy as np
import pytest

import tracer
from reference.convert import look_at_matrix
from reference.variant import choose_variant

FILES = sorted((Path(__file__).parents[1] / "tracer" / "xml").glob("*.xml"))
# Mitsuba's scalar variants hold transforms and points in float32.
FLOAT32_TOLERANCE = 1e-5


def _both(path: Path):
    choose_variant()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ours = tracer.load_scene(path)
    return ours, mi.load_file(str(path), optimize=False)


@pytest.mark.parametrize("path", FILES, ids=[p.name for p in FILES])
def test_mitsuba_reads_the_same_camera_and_lights(path):
    ours, theirs = _both(path)
    sensor = theirs.sensors()[0]
    to_world = np.array(sensor.world_transform().matrix, dtype=float).reshape(4, 4)
    assert np.allclose(to_world, look_at_matrix(ours), atol=FLOAT32_TOLERANCE)
    assert float(np.ravel(mi.traverse(sensor)["x_fov"])[0]) == pytest.approx(
        ours.camera.fov, rel=FLOAT32_TOLERANCE
    )
    assert list(sensor.film().size()) == [ours.camera.width, ours.camera.height]
    emitters = theirs.emitters()
    assert len(emitters) == len(ours.lights)
    for emitter, light in zip(emitters, ours.lights, strict=True):
        params = mi.traverse(emitter)
        assert np.allclose(np.ravel(params["position"]), light.position, atol=FLOAT32_TOLERANCE)
        expected = np.multiply(light.color, light.intensity)
        assert np.allclose(np.ravel(params["intensity.value"]), expected, rtol=FLOAT32_TOLERANCE)


@pytest.mark.parametrize("path", FILES, ids=[p.name for p in FILES])
def test_mitsuba_places_the_same_shapes(path):
    ours, theirs = _both(path)
    lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
    for obj in ours.objects:
        if obj.kind == "sphere":
            points = np.array([obj.center]) + [[-obj.radius], [obj.radius]]
        elif obj.kind == "mesh":
            points = obj.vertices
        elif obj.kind == "triangle":
            points = np.array(obj.vertices)
        else:  # a finite cylinder: its ends, widened across its axis
            ends = np.array([obj.p0, obj.p1])
            axis = (ends[1] - ends[0]) / np.linalg.norm(ends[1] - ends[0])
            reach = obj.radius * np.sqrt(1 - axis**2)
            points = np.concatenate([ends - reach, ends + reach])
        lo, hi = np.minimum(lo, points.min(0)), np.maximum(hi, points.max(0))
    box = theirs.bbox()
    assert np.allclose(np.reshape([box.min, box.max], (2, 3)), [lo, hi], atol=1e-3)


def test_mitsuba_and_the_import_take_the_same_parameters():
    path = Path(__file__).parents[1] / "tracer" / "xml" / "docs-style-first.xml"
    given = {"res": "24", "spp": "4"}
    choose_variant()
    ours = tracer.load_scene(path, parameters=given)
    theirs = mi.load_file(str(path), optimize=False, **given)
    assert list(theirs.sensors()[0].film().size()) == [ours.camera.width, ours.camera.height]
    assert theirs.sensors()[0].sampler().sample_count() == ours.render.spp == 4
    with pytest.raises(RuntimeError, match="unused"):
        mi.load_file(str(path), optimize=False, speed="2")  # as the import refuses it
