"""The bench's anchor (plain Whitted, no AOVs, optimised scene) computes the image of
the conformance integrator: at equal spp, seed and sampler, the same pixels."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from conftest import ROOT

import tracer
from reference.anchor import render_anchor
from reference.render import render_reference

# The two integrators add the same terms in the same order, but in kernels of their
# own (and an optimised scene merges meshes): pixels may differ by float32 rounding,
# a few ulps of the peak. Seen: at most 2.4e-7 of it on the bench scenes at 64x48.
SAME_IMAGE_RTOL = 1e-6
# Small and cheap, still every kind of path: an odd size, 4 samples a pixel in passes of 4.
WIDTH, HEIGHT, SPP = 48, 36, 4
SCENES = [
    "bench/showcase-640.toml",  # every primitive kind, reflections
    "bench/mirrors-and-mesh.toml",  # a mesh (merged by optimize=True), a blend, coloured lights
    "falloff-none.toml",
    "interreflection.toml",  # background after reflections
    "two-sided.toml",
]


def small(name: str) -> tracer.Scene:
    scene = tracer.load_scene(ROOT / "scenes" / name)
    camera = dataclasses.replace(scene.camera, width=WIDTH, height=HEIGHT)
    return dataclasses.replace(scene, camera=camera)


@pytest.mark.parametrize(
    ("name", "sampler"), [(n, "stratified") for n in SCENES] + [(SCENES[0], "independent")]
)
def test_anchor_renders_the_conformance_integrators_image(variant, name, sampler):
    if variant != "llvm_ad_rgb":
        pytest.skip("the anchor is the llvm variant")
    scene = small(name)
    plain = render_anchor(scene, SPP, seed=5, sampler=sampler)
    aov = render_reference(scene, SPP, seed=5, sampler=sampler)
    assert plain.image.shape == aov.image.shape == (HEIGHT, WIDTH, 3)
    assert plain.image.max() > 0.0  # something is lit
    peak = float(np.abs(aov.image).max())
    assert np.abs(plain.image - aov.image).max() <= SAME_IMAGE_RTOL * peak
    assert plain.compile_seconds is not None  # llvm reports its compile time


def test_anchor_differs_at_another_seed(variant):
    """The comparison above can fail: another seed's samples give other pixels."""
    if variant != "llvm_ad_rgb":
        pytest.skip("the anchor is the llvm variant")
    scene = small(SCENES[0])
    a = render_anchor(scene, SPP, seed=5, sampler="independent").image
    b = render_reference(scene, SPP, seed=6, sampler="independent").image
    assert np.abs(a - b).max() > SAME_IMAGE_RTOL * float(np.abs(b).max())
