"""Fuzzing the loader and the renderer in-process: any input either loads and
renders finite values, or is refused with a SceneError; nothing else escapes.

CI runs FUZZ_EXAMPLES = 1000 generated scenes; the longer documented run is
`TRACER_FUZZ_EXAMPLES=10000 python -m pytest tests/tracer/test_fuzz.py`.
"""

import math
import os
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import tracer

FUZZ_EXAMPLES = int(os.environ.get("TRACER_FUZZ_EXAMPLES", "1000"))

# A valid scene first, then sometimes one mutation: a fuzzer that only sends
# garbage never gets past the loader to the renderer.
coord = st.floats(-6, 6, allow_nan=False)
vec3 = st.lists(coord, min_size=3, max_size=3)
colour = st.lists(st.floats(0, 1), min_size=3, max_size=3)
HOSTILE = [0.0, -1.0, 1e-300, 1e300, 1e9, math.inf, -math.inf, math.nan, "x", [1, 2], True, {}]


@st.composite
def objects(draw):
    kind = draw(st.sampled_from(["sphere", "plane", "cylinder", "cylinder-finite", "triangle"]))
    body: dict = {"type": "cylinder" if kind.startswith("cylinder") else kind}
    radius = st.floats(1e-3, 3)
    if kind == "sphere":
        body |= {"center": draw(vec3), "radius": draw(radius)}
    elif kind == "plane":
        body |= {"normal": draw(vec3), "d": draw(coord)}
    elif kind == "cylinder":
        body |= {"axis": draw(st.sampled_from("xyz")), "center": draw(vec3), "radius": draw(radius)}
    elif kind == "cylinder-finite":
        body |= {"p0": draw(vec3), "p1": draw(vec3), "radius": draw(radius)}
        body["caps"] = draw(st.booleans())
    else:
        body["vertices"] = draw(st.lists(vec3, min_size=3, max_size=3))
    body["material"] = draw(st.sampled_from(["matte", "mirror"]))
    return body


@st.composite
def valid_docs(draw):
    return {
        "scene": {"title": draw(st.text(max_size=20)), "features": ["sphere"]},
        "camera": {
            "position": draw(vec3),
            "look_at": draw(vec3),
            "up": draw(vec3),
            "fov": draw(st.floats(1, 170)),
            "width": draw(st.integers(1, 9)),
            "height": draw(st.integers(1, 7)),
        },
        "render": {
            "spp": draw(st.sampled_from([1, 4, 9])),
            "max_depth": draw(st.integers(1, 6)),
            "falloff": draw(st.sampled_from(["inverse-square", "none"])),
            "background": draw(colour),
        },
        "materials": {
            "matte": {"color": draw(colour), "two_sided": draw(st.booleans())},
            "mirror": {"color": draw(colour), "reflectivity": draw(st.floats(0, 1))},
        },
        "lights": [
            {"position": draw(vec3), "intensity": draw(st.floats(0, 100)), "color": draw(colour)}
            for _ in range(draw(st.integers(1, 3)))
        ],
        "objects": draw(st.lists(objects(), min_size=1, max_size=5)),
    }


def _tables(doc: dict) -> list[dict]:
    return [doc[k] for k in ("scene", "camera", "render")] + [
        *doc["materials"].values(),
        *doc["lights"],
        *doc["objects"],
    ]


@st.composite
def scene_docs(draw):
    """A valid scene, or one with a single mutation: a hostile value, a lost or misspelt key."""
    doc = draw(valid_docs())
    action = draw(st.sampled_from(["none", "none", "value", "drop", "misspell"]))
    if action == "none":
        return doc
    table = draw(st.sampled_from(_tables(doc)))
    key = draw(st.sampled_from(sorted(table)))
    if action == "value":
        table[key] = draw(st.sampled_from(HOSTILE))
    elif action == "drop":
        del table[key]
    else:
        table[key[:-1] + "q"] = table.pop(key)
    return doc


def toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return (
            "nan"
            if math.isnan(v)
            else ("inf" if v == math.inf else "-inf" if v == -math.inf else repr(v))
        )
    if isinstance(v, int):
        return str(v)
    if isinstance(v, dict):
        return "{}"
    if isinstance(v, str):
        return '"' + v.encode("unicode_escape").decode("ascii").replace('"', '\\"') + '"'
    return "[" + ", ".join(toml_value(x) for x in v) + "]"


def to_toml(doc: dict) -> str:
    out = []
    for section in ("scene", "camera", "render"):
        out.append(f"[{section}]")
        out += [f"{k} = {toml_value(v)}" for k, v in doc[section].items() if v is not None]
    for name, body in doc["materials"].items():
        out.append(f"[materials.{name}]")
        out += [f"{k} = {toml_value(v)}" for k, v in body.items()]
    for table in ("lights", "objects"):
        for body in doc[table]:
            out.append(f"[[{table}]]")
            out += [f"{k} = {toml_value(v)}" for k, v in body.items()]
    return "\n".join(out) + "\n"


@settings(
    max_examples=FUZZ_EXAMPLES,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
@given(scene_docs())
def test_any_scene_loads_and_renders_finite_or_is_refused(doc):
    text = to_toml(doc)
    try:
        scene = tracer.parse_scene(Path("fuzz.toml"), text.encode())
    except tracer.SceneError as err:
        assert str(err).startswith("fuzz.toml") and "\n" not in str(err)
        return
    result = tracer.render(scene, spp=1, threads=1)
    assert np.isfinite(result.image).all()
    assert (result.image >= 0).all()


@settings(max_examples=max(100, FUZZ_EXAMPLES // 5), deadline=None)
@given(st.binary(max_size=300))
def test_arbitrary_bytes_are_refused_cleanly(data):
    try:
        tracer.parse_scene(Path("junk.toml"), data)
    except tracer.SceneError:
        pass
