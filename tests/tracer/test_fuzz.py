"""Fuzzing the loader and the renderer in-process: any input either loads and
renders finite values, or is refused with a SceneError; nothing else escapes.
Hostile files too (special files, parser bombs, image and mesh bombs, as a scene,
a mesh or a `compare` input) must each end as one line of SceneError or
UsageError, quickly: every such call runs under `tests.hostile.guard`, so a
FIFO that blocks or a read that never ends fails the test instead of hanging it.

CI runs FUZZ_EXAMPLES = 1000 generated scenes and a fifth as many hostile
files; the longer documented run is
`TRACER_FUZZ_EXAMPLES=10000 python -m pytest tests/tracer/test_fuzz.py`.
"""

import math
import os
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import tracer
from harness.commands.compare import compare
from harness.errors import UsageError
from tests.hostile import (
    GUARD_SECONDS,
    SPECIAL_KINDS,
    guard,
    npy_declaring,
    png_declaring,
    special_file,
)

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


# ---- hostile files ---------------------------------------------------------------

HOSTILE_EXAMPLES = max(20, FUZZ_EXAMPLES // 5)
MESH_BODY = (
    "[materials.m]\ncolor = [0.5, 0.5, 0.5]\n[[lights]]\nposition = [0, 5, -5]\nintensity = 1\n"
    '[[objects]]\ntype = "mesh"\nfile = "{name}"\nmaterial = "m"\n'
)
GOOD_SCENE = (
    '[scene]\ntitle = "t"\nfeatures = ["mesh"]\n[camera]\nposition = [0, 0, -5]\n'
    "look_at = [0, 0, 0]\nfov = 40\nwidth = 4\nheight = 3\n" + MESH_BODY
)


@st.composite
def toml_bombs(draw) -> bytes:
    """Scene text that would make tomllib recurse, grind or raise: deep nesting, many
    dotted parts, long lines, integers past Python's digit limit."""
    kind = draw(st.sampled_from(["nest", "dotted", "header", "int", "line"]))
    n = draw(st.integers(17, 3000) if kind == "nest" else st.integers(5, 60_000))
    if kind == "nest":
        opener = draw(st.sampled_from(["[", "{a="]))
        value = opener * n + "1" * (opener != "[") + ("]" if opener == "[" else "}") * n
        text = f"x = {value}\n"
    elif kind == "dotted":
        text = "x" + ".a" * (n - 1) + " = 1\n"
    elif kind == "header":
        text = "[" + ".".join(["t"] * n) + "]\n"
    elif kind == "int":
        text = "x = 1" + "0" * (4300 + n) + "\n"
    else:
        text = 'x = "' + "a" * (4100 + n) + '"\n'
    return (GOOD_SCENE.format(name="m.obj") + text).encode()


@st.composite
def mesh_bombs(draw) -> tuple[str, bytes]:
    """A mesh file whose header or numbers must be refused before any allocation."""
    kind = draw(st.sampled_from(["vertices", "faces", "float", "scalar", "obj"]))
    count = draw(st.integers(6_000_000, 10**30))
    vertex = f"element vertex {count if kind == 'vertices' else 3}\n"
    vertex += "property float x\nproperty float y\nproperty float z\n"
    face = f"element face {count if kind == 'faces' else 1}\n"
    face += {
        "float": "property list uchar float vertex_indices\n",
        "scalar": "property int vertex_indices\n",
    }.get(kind, "property list uchar int vertex_indices\n")
    if kind == "obj":
        digit = draw(st.sampled_from(["1_0", "\u0661", "\u0e51", "\uff11", "1e5_0"]))
        return "m.obj", f"v {digit} 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".encode()
    header = f"ply\nformat binary_little_endian 1.0\n{vertex}{face}end_header\n"
    return "m.ply", header.encode() + b"\0" * draw(st.integers(0, 4096))


@st.composite
def image_bombs(draw) -> tuple[str, bytes]:
    """A PNG or .npy file that declares more pixels than the image limits."""
    side = st.integers(1, 2**31 - 1)
    w, h = draw(side), draw(side)
    if w * h <= tracer.limits.MAX_IMAGE_PIXELS and max(w, h) <= tracer.limits.MAX_IMAGE_SIDE:
        w = tracer.limits.MAX_IMAGE_SIDE + 1
    if draw(st.booleans()):
        return "bomb.png", png_declaring(w, h)
    return "bomb.npy", npy_declaring((h, w, 3))


@st.composite
def hostile_cases(draw) -> tuple[str, str, object]:
    """(role, what, payload): a special file, or a bomb, as the input of one role."""
    role = draw(st.sampled_from(["scene", "mesh", "compare"]))
    if draw(st.booleans()):
        return role, "special", draw(st.sampled_from(SPECIAL_KINDS))
    bombs = {"scene": toml_bombs(), "mesh": mesh_bombs(), "compare": image_bombs()}
    return role, "bomb", draw(bombs[role])


def _hostile_input(folder: Path, role: str, what: str, payload) -> Path:
    """Write the hostile file of one case into `folder`; the path to give its role."""
    if role == "scene":
        path = folder / "s.toml"
        if what == "special":
            return special_file(payload, path)
        path.write_bytes(payload)
        return path
    if role == "mesh":
        name = "m.obj"
        if what == "special":
            special_file(payload, folder / name)
        else:
            name, data = payload
            (folder / name).write_bytes(data)
        path = folder / "s.toml"
        path.write_text(GOOD_SCENE.format(name=name))
        return path
    if what == "special":
        return special_file(payload, folder / "a.npy")
    name, data = payload
    (folder / name).write_bytes(data)
    return folder / name


@settings(
    max_examples=HOSTILE_EXAMPLES,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
@given(hostile_cases())
def test_hostile_files_end_as_one_line_quickly(case):
    role, what, payload = case
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        path = _hostile_input(folder, role, what, payload)
        good = folder / "good.npy"
        np.save(good, np.zeros((2, 2, 3), np.float32))
        start = time.perf_counter()
        with guard(), pytest.raises((tracer.SceneError, UsageError)) as info:
            if role == "compare":
                compare(path, good)
            else:
                tracer.load_scene(path)
        assert time.perf_counter() - start < GUARD_SECONDS
    line = str(info.value)
    assert "\n" not in line and "\x1b" not in line
    assert line.startswith(str(path)), line
