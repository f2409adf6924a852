"""Helpers for the tracer's tests: scenes from TOML text, without files."""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

import tracer

BASE = """
[scene]
title = "test"
features = ["sphere"]

[camera]
position = [0, 0, -5]
look_at = [0, 0, 0]
fov = {fov}
width = {width}
height = {height}

[render]
spp = {spp}
max_depth = {max_depth}
falloff = "{falloff}"
background = {background}
"""


def scene_text(
    body: str,
    width: int = 33,
    height: int = 25,
    spp: int = 1,
    fov: float = 40.0,
    max_depth: int = 4,
    falloff: str = "inverse-square",
    background: str = "[0, 0, 0]",
) -> tracer.Scene:
    """Scene TOML whose header is BASE and whose materials, lights and objects are `body`."""
    text = BASE.format(
        width=width,
        height=height,
        spp=spp,
        fov=fov,
        max_depth=max_depth,
        falloff=falloff,
        background=background,
    )
    return text + textwrap.dedent(body)


def scene_from(body: str, **header) -> tracer.Scene:
    """The parsed `scene_text(body, **header)`."""
    return tracer.parse_scene(Path("test.toml"), scene_text(body, **header).encode())


def one_object(kind: str, fields: str) -> tracer.Scene:
    """A scene of one object of `kind` (its other TOML lines in `fields`), grey, one light."""
    return scene_from(
        f"""
        [materials.m]
        color = [0.5, 0.5, 0.5]
        [[lights]]
        position = [0, 5, -5]
        intensity = 10
        [[objects]]
        type = "{kind}"
        {fields}
        material = "m"
        """
    )


@pytest.fixture
def make_scene():
    return scene_from
