"""Virtual dispatch (shape.h) exists only to be measured: it must give the same image."""

from pathlib import Path

import pytest

import tracer

SCENES = Path(__file__).parents[2] / "scenes"


@pytest.mark.parametrize(
    "name", ["tutorial-showcase", "shadows-every-kind", "mesh-icosphere", "triangle-back"]
)
def test_virtual_dispatch_renders_the_same_bytes(name):
    scene = tracer.load_scene(SCENES / f"{name}.toml")
    kind = tracer.render(scene, spp=4)
    virtual = tracer.render(scene, spp=4, dispatch="virtual")
    assert virtual.image.tobytes() == kind.image.tobytes()
    assert virtual.shadowed.tobytes() == kind.shadowed.tobytes()
    assert virtual.rays == kind.rays


def test_unknown_dispatch_and_unsupported_combinations_are_refused():
    scene = tracer.load_scene(SCENES / "tutorial-showcase.toml")
    with pytest.raises(ValueError, match="dispatch must be one of kind, virtual"):
        tracer.render(scene, spp=1, dispatch="vtable")
    with pytest.raises(ValueError, match="robust numerics without faults"):
        tracer.render(scene, spp=1, dispatch="virtual", numerics="tutorial")
