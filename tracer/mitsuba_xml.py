"""Mitsuba 3 XML into Mitsuba's own dictionary form (what ``mi.load_dict`` takes).

The file is read within the scene bounds (a regular file of at most
MAX_SCENE_BYTES with its includes, `tracer.xml_tree` for the XML itself), then
``<default>`` parameters are substituted for ``$name`` in attribute values,
``<include>`` files (inside the scene's folder unless `allow_outside`) are
spliced in, property elements become values (``rgb`` as ``{"type": "rgb",
"value": [r, g, b]}``, a one-number ``spectrum`` as ``{"type": "spectrum",
"value": v}``, ``point`` and ``vector`` as 3 floats, ``transform`` as a
`Transform`), and ``<ref id>`` stays ``{"type": "ref"}``
for `tracer.mitsuba_dict`, which maps the dictionary onto the scene model.
Every plugin dictionary carries ``WHERE``: the file and line it came from and
its tag, so an error names them.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from . import limits, transform
from .errors import SceneError, UnusedParameters
from .regular_file import InputFileError, InputTooLarge, read_bounded
from .xml_tree import XmlCount, XmlNode, parse_xml

# The key of a plugin dictionary that says where it was written: a `Where`.
WHERE = "__where__"
# Tags of plugin elements (each has a `type`), and of property elements.
PLUGIN_TAGS = (
    "sensor",
    "film",
    "rfilter",
    "sampler",
    "emitter",
    "shape",
    "bsdf",
    "integrator",
    "texture",
    "medium",
    "phase",
    "volume",
)
_PROPERTY_TAGS = (
    "float",
    "integer",
    "boolean",
    "string",
    "point",
    "vector",
    "rgb",
    "spectrum",
    "transform",
)
_PARAMETER = re.compile(r"\$([A-Za-z_][A-Za-z0-9_]*)")
_NUMBER = re.compile(r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_INTEGER = re.compile(r"[+-]?[0-9]{1,18}")
_SEPARATOR = re.compile(r"[\s,]+")
_SUPPORTED_VERSIONS = ("2.", "3.")


@dataclass(frozen=True)
class Where:
    """A plugin's place: its file, where in it (``line 12``, or a dictionary's key path),
    its tag (``shape``) and type (``sphere``), for error messages."""

    file: Path
    key: str
    tag: str
    type: str

    def fail(self, message: str) -> SceneError:
        return SceneError(self.file, self.key, f"{self.tag} '{self.type}': {message}")


@dataclass(frozen=True, eq=False)
class Transform:
    """A ``<transform>``: its 4x4 matrix, and (origin, target, up) when it is one lookat."""

    matrix: np.ndarray
    lookat: tuple[tuple[float, ...], ...] | None = None


@dataclass
class _Read:
    """One scene's reading: its folder, the files read, parameters, the element count."""

    folder: Path
    allow_outside: bool
    params: dict[str, str]
    sources: list[tuple[Path, bytes]] = field(default_factory=list)
    count: XmlCount = field(default_factory=XmlCount)
    unnamed: int = 0
    used: set[str] = field(default_factory=set)  # parameters some ``$name`` spelled


def _fail(node: XmlNode, message: str) -> SceneError:
    return SceneError(node.file, f"line {node.line}", f"<{node.tag}>: {message}")


def _attr(node: XmlNode, read: _Read, name: str, default: str | None = None) -> str:
    """Attribute `name` with ``$parameters`` substituted; required unless `default`."""
    if name not in node.attrs:
        if default is None:
            raise _fail(node, f"missing attribute '{name}'")
        return default
    return _substitute(node, read, node.attrs[name])


def _substitute(node: XmlNode, read: _Read, text: str) -> str:
    def value(match: re.Match) -> str:
        if match.group(1) not in read.params:
            raise _fail(node, f"${match.group(1)} has no <default> and no value given")
        read.used.add(match.group(1))
        return read.params[match.group(1)]

    return _PARAMETER.sub(value, text)


def _numbers(node: XmlNode, text: str, counts: tuple[int, ...]) -> list[float]:
    words = [w for w in _SEPARATOR.split(text.strip()) if w]
    if len(words) not in counts or not all(_NUMBER.fullmatch(w) for w in words):
        want = " or ".join(str(c) for c in counts)
        raise _fail(node, f"expected {want} numbers, got '{text}'")
    return [float(w) for w in words]


def _vector(node: XmlNode, read: _Read, default: float) -> list[float]:
    """``value="x, y, z"`` (or one number for all three), or x / y / z attributes."""
    if "value" in node.attrs:
        values = _numbers(node, _attr(node, read, "value"), (1, 3))
        return values * 3 if len(values) == 1 else values
    return [
        _numbers(node, _attr(node, read, axis, repr(default)), (1,))[0] for axis in ("x", "y", "z")
    ]


def _transform(node: XmlNode, read: _Read) -> Transform:
    matrix = np.eye(4)
    lookat = None
    for op in node.children:
        step, lookat = _transform_op(op, read), None
        if op.tag == "lookat" and len(node.children) == 1:
            lookat = tuple(
                tuple(_numbers(op, _attr(op, read, k), (3,))) for k in ("origin", "target", "up")
            )
        matrix = step @ matrix
    if not np.all(np.isfinite(matrix)):
        raise _fail(node, "the transform is not finite")
    return Transform(matrix, lookat)


def _transform_op(op: XmlNode, read: _Read) -> np.ndarray:
    if op.tag == "translate":
        return transform.translate(_vector(op, read, 0.0))
    if op.tag == "scale":
        return transform.scale(_vector(op, read, 1.0))
    if op.tag == "rotate":
        axis = _vector(op, read, 0.0)
        if not any(axis):
            raise _fail(op, "expected a non-zero rotation axis")
        return transform.rotate(axis, _numbers(op, _attr(op, read, "angle"), (1,))[0])
    if op.tag == "matrix":
        values = _numbers(op, _attr(op, read, "value"), (16, 9))
        if len(values) == 16:
            return np.array(values).reshape(4, 4)
        m = np.eye(4)
        m[:3, :3] = np.array(values).reshape(3, 3)
        return m
    if op.tag == "lookat":
        o, t, u = (_numbers(op, _attr(op, read, k), (3,)) for k in ("origin", "target", "up"))
        if o == t:
            raise _fail(op, "origin and target are the same point")
        f = np.subtract(t, o)
        if np.linalg.norm(np.cross(u, f)) <= 1e-9 * np.linalg.norm(u) * np.linalg.norm(f):
            raise _fail(op, "up is zero or parallel to the viewing direction")
        return transform.look_at(o, t, u)
    raise _fail(op, "not a transform operation (translate, rotate, scale, matrix, lookat)")


def _property(node: XmlNode, read: _Read) -> Any:
    tag = node.tag
    if tag == "float":
        return _numbers(node, _attr(node, read, "value"), (1,))[0]
    if tag == "integer":
        text = _attr(node, read, "value").strip()
        if not _INTEGER.fullmatch(text):
            raise _fail(node, f"expected an integer, got '{text}'")
        return int(text)
    if tag == "boolean":
        text = _attr(node, read, "value").strip().lower()
        if text not in ("true", "false"):
            raise _fail(node, f"expected true or false, got '{text}'")
        return text == "true"
    if tag == "string":
        return _attr(node, read, "value")
    if tag in ("point", "vector"):
        return _vector(node, read, 0.0)
    if tag in ("rgb", "spectrum"):
        return _colour(node, read)
    if tag == "transform":
        return _transform(node, read)
    raise _fail(node, "not an element of Mitsuba's scene format")


def _colour(node: XmlNode, read: _Read) -> dict:
    text = _attr(node, read, "value")
    if node.tag == "spectrum" and ":" in text:
        raise _fail(
            node,
            "a sampled spectrum (wavelength:value pairs) is not in the subset;"
            " give an rgb value or one number",
        )
    if node.tag == "spectrum":
        return {"type": "spectrum", "value": _numbers(node, text, (1,))[0]}
    values = _numbers(node, text, (1, 3))
    return {"type": "rgb", "value": values * 3 if len(values) == 1 else values}


def _plugin(node: XmlNode, read: _Read) -> dict:
    kind = _attr(node, read, "type")
    spec: dict[str, Any] = {
        "type": kind,
        WHERE: Where(node.file, f"line {node.line}", node.tag, kind),
    }
    if "id" in node.attrs:
        spec["id"] = _attr(node, read, "id")
    for i, child in enumerate(node.children):
        key, value = _child(child, read, i)
        if key in spec:
            raise _fail(child, f"'{key}' given twice")
        spec[key] = value
    return spec


def _child(node: XmlNode, read: _Read, index: int) -> tuple[str, Any]:
    """A plugin's child: (its name, its value): a property, a nested plugin or a ref."""
    if node.tag == "ref":
        ref_id = _attr(node, read, "id")
        ref = {
            "type": "ref",
            "id": ref_id,
            WHERE: Where(node.file, f"line {node.line}", "ref", ref_id),
        }
        return _attr(node, read, "name", f"_ref{index}"), ref
    if node.tag in PLUGIN_TAGS:
        name = node.attrs.get("name") or node.attrs.get("id") or f"_{node.tag}{index}"
        return _substitute(node, read, name), _plugin(node, read)
    return _attr(node, read, "name"), _property(node, read)


def _read_file(path: Path, read: _Read, include: XmlNode | None = None) -> XmlNode:
    """Read and parse `path`; a file that cannot be read is named with the `include`
    element that asked for it (its file and line), when it was included."""
    used = sum(len(data) for _, data in read.sources)
    try:
        data = read_bounded(path, limits.MAX_SCENE_BYTES - used)
    except (InputFileError, OSError) as err:
        why = f"cannot read: {err.strerror}" if not isinstance(err, InputFileError) else str(err)
        if include is None:
            raise SceneError(path, "", why) from None
        if isinstance(err, InputTooLarge):  # the limit counts the scene and its includes
            why += " (a scene and its includes share it)"
        raise _fail(include, f"'{include.attrs.get('filename', '')}' ({path}): {why}") from None
    read.sources.append((path, data))
    root = parse_xml(path, data, read.count)
    if root.tag != "scene":
        raise _fail(root, "expected <scene> as the root element")
    return root


def _include(node: XmlNode, read: _Read, depth: int) -> list[tuple[str, Any]]:
    name = _attr(node, read, "filename")
    if "\0" in name:
        raise _fail(node, "the file name contains a NUL character")
    try:
        path = (node.file.parent / name).resolve()
    except (OSError, RuntimeError) as err:
        raise _fail(node, f"cannot resolve '{name}': {err}") from None
    if not read.allow_outside and not path.is_relative_to(read.folder):
        raise _fail(node, f"'{name}' leaves the scene's folder (pass --allow-outside to permit it)")
    if depth >= limits.MAX_XML_INCLUDE_DEPTH:
        raise _fail(
            node,
            f"includes nested deeper than the limit {limits.MAX_XML_INCLUDE_DEPTH}"
            " (does a file include itself?)",
        )
    if len(read.sources) > limits.MAX_XML_INCLUDES:
        raise _fail(node, f"more than {limits.MAX_XML_INCLUDES} included files (the limit)")
    return _scene_children(_read_file(path, read, node), read, depth + 1)


def _scene_children(root: XmlNode, read: _Read, depth: int) -> list[tuple[str, Any]]:
    """The scene's entries (key, plugin dict), defaults applied and includes spliced in."""
    out: list[tuple[str, Any]] = []
    for node in root.children:
        if node.tag == "default":
            read.params.setdefault(_attr(node, read, "name"), _attr(node, read, "value"))
        elif node.tag == "include":
            out += _include(node, read, depth)
        elif node.tag in PLUGIN_TAGS:
            read.unnamed += 1
            key = _attr(node, read, "id", f"_unnamed_{read.unnamed:04d}")
            out.append((key, _plugin(node, read)))
        elif node.tag in _PROPERTY_TAGS:  # a scene property, such as Embree's options
            out.append((_attr(node, read, "name"), _property(node, read)))
        else:
            raise _fail(
                node, "not allowed directly in <scene> (expected a plugin, <default> or <include>)"
            )
    return out


def _used_twice(path: Path, key: str, first: Any, second: Any) -> SceneError:
    """The error of a scene entry named twice, at the second one's line where known."""
    where = [v.get(WHERE) if isinstance(v, dict) else None for v in (first, second)]
    if not all(isinstance(w, Where) for w in where):
        return SceneError(path, "", f"id or property '{key}' is used twice")
    return SceneError(
        where[1].file,
        where[1].key,
        f"id or property '{key}' is used twice (first at {where[0].key})",
    )


@dataclass(frozen=True)
class MitsubaXml:
    """A read XML scene: Mitsuba's dictionary form, and every file read with its bytes."""

    spec: dict[str, Any]
    sources: tuple[tuple[Path, bytes], ...]


def read_mitsuba_xml(
    path: Path, allow_outside: bool = False, params: dict[str, str] | None = None
) -> MitsubaXml:
    """Read the Mitsuba XML scene at `path` (its includes, defaults and `params`); as
    Mitsuba, a name in `params` that no ``$name`` of the files uses is refused."""
    read = _Read(path.parent.resolve(), allow_outside, dict(params or {}))
    root = _read_file(path, read)
    version = _attr(root, read, "version", "")
    if not version.startswith(_SUPPORTED_VERSIONS):
        raise _fail(root, f"expected version=\"3.x.y\" (or 2.x), got '{version}'")
    spec: dict[str, Any] = {"type": "scene"}
    for key, value in _scene_children(root, read, 0):
        if key in spec:
            raise _used_twice(path, key, spec[key], value)
        spec[key] = value
    unused = sorted(set(params or {}) - read.used)
    if unused:  # as Mitsuba's own parser: a value given for nothing is a mistake
        raise UnusedParameters(path, unused)
    return MitsubaXml(spec, tuple(read.sources))
