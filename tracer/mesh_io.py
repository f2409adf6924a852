"""Reading triangle meshes: OBJ (parsed here) and PLY (the `plyfile` library).

PLY comes in ASCII and binary little- and big-endian; plyfile reads all three
and is small and well kept, so it is used rather than a parser of our own.
OBJ is a line format simple enough to parse here, which lets an error name
its line. Polygons are triangulated as fans, vertex normals and texture
coordinates are ignored (flat shading with the file's winding), and
degenerate triangles are dropped and counted.
"""

from __future__ import annotations

import os
import re
from array import array
from dataclasses import dataclass
from pathlib import Path
from typing import BinaryIO

import numpy as np

from . import limits
from .regular_file import open_regular

MESH_SUFFIXES = (".obj", ".ply")
# Twice a triangle's area against its longest edge squared: below this it has
# no usable normal (collinear or repeated vertices), the same test as the loader's.
DEGENERATE_RATIO = 1e-12
# OBJ keywords that carry nothing the flat-shaded model uses.
_OBJ_IGNORED = {"vn", "vt", "vp", "o", "g", "s", "usemtl", "mtllib", "l", "p", "cstype", "deg"}
# OBJ numbers are ASCII decimal: Python's float() and int() would also take "1_0" or
# Unicode digits, which no OBJ writer means. nan and inf are read, to be refused by name.
_OBJ_NUMBER = re.compile(
    r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?|[+-]?(?i:nan|inf|infinity)"
)
_OBJ_INDEX = re.compile(r"[+-]?[0-9]+")


class MeshError(ValueError):
    """A mesh file that cannot be read; the message names the line or element."""


@dataclass(frozen=True, eq=False)
class MeshData:
    vertices: np.ndarray  # float64 (N, 3)
    faces: np.ndarray  # int32 (M, 3), degenerate triangles removed
    dropped: int  # degenerate triangles removed

    @property
    def triangles(self) -> int:
        """Triangles the file holds, degenerate ones included."""
        return len(self.faces) + self.dropped


@dataclass(frozen=True)
class _Budget:
    """How many vertices and triangles a read may still return (a scene's limits less
    what its other meshes took), so that a file is refused as soon as it passes them."""

    vertices: int
    triangles: int

    def check(self, what: str, count: int) -> None:
        budget = getattr(self, what)
        limit = limits.MAX_VERTICES if what == "vertices" else limits.MAX_TRIANGLES
        if count > budget:
            left = "" if budget == limit else f" of the scene's {budget} left"
            raise MeshError(f"{count} {what} exceed the limit {limit}{left}")


def _fan(polygon: list[int]) -> list[tuple[int, int, int]]:
    return [(polygon[0], polygon[i], polygon[i + 1]) for i in range(1, len(polygon) - 1)]


def _obj_index(token: str, count: int, line: int) -> int:
    text = token.split("/", 1)[0]
    if not _OBJ_INDEX.fullmatch(text) or len(text) > 20:
        raise MeshError(f"line {line}: bad face index {token!r}")
    i = int(text)
    if i == 0 or not -count <= i <= count:
        raise MeshError(f"line {line}: face index {i} out of range ({count} vertices so far)")
    return i - 1 if i > 0 else count + i  # negative indices count back from the last vertex


def _obj_vertex(args: list[str], line: int) -> tuple[float, float, float]:
    if len(args) < 3 or not all(_OBJ_NUMBER.fullmatch(a) for a in args[:3]):
        raise MeshError(f"line {line}: expected 3 numbers after 'v' (ASCII decimal)")
    return float(args[0]), float(args[1]), float(args[2])


def _obj_lines(f):
    """(number, text) of each line, refusing one longer than the limit before it is
    whole, and a file that grows past MAX_MESH_BYTES while it is read."""
    cap = limits.MAX_MESH_LINE_CHARS
    number = total = 0
    while raw := f.readline(cap + 1):
        number += 1
        total += len(raw)
        if len(raw) > cap:
            raise MeshError(f"line {number}: longer than {cap} characters (the limit)")
        if total > limits.MAX_MESH_BYTES:
            raise MeshError(f"more than {limits.MAX_MESH_BYTES} bytes (the limit)")
        yield number, raw


def _open_mesh(path: Path) -> BinaryIO:
    """`path` opened as a regular file of at most MAX_MESH_BYTES."""
    f = open_regular(path)
    size = os.fstat(f.fileno()).st_size
    if size > limits.MAX_MESH_BYTES:
        f.close()
        raise MeshError(f"{size} bytes exceed the limit {limits.MAX_MESH_BYTES}")
    return f


def read_obj(path: Path, budget: _Budget | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and fan-triangulated faces of an OBJ file, refused as soon as either
    count passes its limit (`budget`, by default the scene limits)."""
    budget = budget or _Budget(limits.MAX_VERTICES, limits.MAX_TRIANGLES)
    vertices = array("d")
    faces = array("q")
    count = 0
    with _open_mesh(path) as raw_file:
        f = open(raw_file.fileno(), encoding="utf-8", errors="strict", closefd=False)
        for number, raw in _obj_lines(f):
            parts = raw.split("#", 1)[0].split()
            if not parts:
                continue
            key, args = parts[0], parts[1:]
            if key == "v":
                vertices.extend(_obj_vertex(args, number))
                count += 1
                budget.check("vertices", count)
            elif key == "f":
                if len(args) < 3:
                    raise MeshError(f"line {number}: a face needs at least 3 vertices")
                polygon = [_obj_index(a, count, number) for a in args]
                for tri in _fan(polygon):
                    faces.extend(tri)
                budget.check("triangles", len(faces) // 3)
            elif key not in _OBJ_IGNORED:
                raise MeshError(f"line {number}: unknown OBJ statement {key!r}")
    return (
        np.frombuffer(vertices, np.float64).reshape(-1, 3).copy(),
        np.frombuffer(faces, np.int64).reshape(-1, 3).copy(),
    )


# ---- PLY: the header is read and checked here, the data by plyfile ----------------

_PLY_FORMATS = ("ascii", "binary_little_endian", "binary_big_endian")
_PLY_INTEGERS = {
    "char": 1, "uchar": 1, "int8": 1, "uint8": 1, "short": 2, "ushort": 2, "int16": 2,
    "uint16": 2, "int": 4, "uint": 4, "int32": 4, "uint32": 4,
}  # fmt: skip
_PLY_FLOATS = {"float": 4, "float32": 4, "double": 8, "float64": 8}
_PLY_COUNT = re.compile(r"[0-9]+")


@dataclass
class _PlyElement:
    name: str
    count: int
    scalars: dict[str, str]  # name -> type
    lists: dict[str, tuple[str, str]]  # name -> (count type, item type)


def _ply_header_lines(f: BinaryIO):
    cap = limits.MAX_MESH_LINE_CHARS
    for _ in range(limits.MAX_PLY_HEADER_LINES):
        line = f.readline(cap + 1)
        if not line:
            raise MeshError("PLY header has no end_header")
        if len(line) > cap:
            raise MeshError(f"PLY header line longer than {cap} characters (the limit)")
        try:
            yield line.decode("ascii").split()
        except UnicodeDecodeError:
            raise MeshError("PLY header is not ASCII text") from None
    raise MeshError(f"PLY header longer than {limits.MAX_PLY_HEADER_LINES} lines (the limit)")


def _ply_type(name: str, where: str) -> str:
    if name not in _PLY_INTEGERS and name not in _PLY_FLOATS:
        raise MeshError(f"{where}: unknown PLY type {name!r}")
    return name


def _ply_element(words: list[str]) -> _PlyElement:
    if len(words) != 3 or not _PLY_COUNT.fullmatch(words[2]):
        raise MeshError(f"bad element line in header: {' '.join(words)!r}")
    if len(words[2]) > 30:  # far past every limit, and short enough to print
        raise MeshError(f"element {words[1]!r}: a count of {len(words[2])} digits")
    return _PlyElement(words[1], int(words[2]), {}, {})


def _ply_property(element: _PlyElement | None, words: list[str]) -> None:
    if element is None:
        raise MeshError("PLY header: a property before any element")
    where = f"element {element.name!r}"
    if words[1:2] == ["list"] and len(words) == 5:
        count_type = _ply_type(words[2], where)
        if count_type not in _PLY_INTEGERS:
            raise MeshError(f"{where}: a list's count type must be an integer, got {count_type}")
        element.lists[words[4]] = (count_type, _ply_type(words[3], where))
    elif len(words) == 3:
        element.scalars[words[2]] = _ply_type(words[1], where)
    else:
        raise MeshError(f"bad property line in header: {' '.join(words)!r}")


def _ply_header(f: BinaryIO) -> tuple[str, list[_PlyElement]]:
    """The format and elements of a PLY header; `f` is left at the first data byte."""
    if f.readline(8).strip() != b"ply":
        raise MeshError("not a PLY file (no 'ply' magic line)")
    fmt, elements = None, []
    for words in _ply_header_lines(f):
        if not words or words[0] in ("comment", "obj_info"):
            continue
        if words[0] == "end_header":
            if fmt is None:
                raise MeshError("PLY header has no format line")
            return fmt, elements
        if words[0] == "format":
            if len(words) != 3 or words[1] not in _PLY_FORMATS:
                raise MeshError(f"unknown PLY format line: {' '.join(words)!r}")
            fmt = words[1]
        elif words[0] == "element":
            elements.append(_ply_element(words))
        elif words[0] == "property":
            _ply_property(elements[-1] if elements else None, words)
        else:
            raise MeshError(f"unknown PLY header line: {' '.join(words)!r}")
    raise AssertionError("unreachable")  # _ply_header_lines raises past its limit


def _face_list(face: _PlyElement) -> str:
    name = next((n for n in ("vertex_indices", "vertex_index") if n in face.lists), None)
    if name is None:
        scalar = next((n for n in ("vertex_indices", "vertex_index") if n in face.scalars), None)
        if scalar:
            raise MeshError(f"element 'face': {scalar} must be a list property, not a scalar")
        raise MeshError("expected face vertex_indices")
    if face.lists[name][1] not in _PLY_INTEGERS:
        raise MeshError(f"element 'face': {name} must be integers, got {face.lists[name][1]}")
    return name


def _min_row_bytes(element: _PlyElement, fmt: str, face_list: str | None) -> int:
    """The fewest bytes one row of `element` can take: a binary value its size, an
    ASCII one a digit and a separator; a face's list at least 3 indices."""

    def size(t: str) -> int:
        return 2 if fmt == "ascii" else {**_PLY_INTEGERS, **_PLY_FLOATS}[t]

    total = sum(size(t) for t in element.scalars.values())
    for name, (count_type, item_type) in element.lists.items():
        total += size(count_type) + (3 * size(item_type) if name == face_list else 0)
    return total


def _check_ply_header(
    fmt: str, elements: list[_PlyElement], data_bytes: int, budget: _Budget
) -> None:
    """Refuse, before plyfile allocates anything, counts beyond the limits or beyond
    what the file's bytes can hold."""
    by_name = {e.name: e for e in elements}
    if "vertex" not in by_name or "face" not in by_name:
        raise MeshError("expected 'vertex' and 'face' elements")
    vertex, face = by_name["vertex"], by_name["face"]
    missing = [c for c in "xyz" if c not in vertex.scalars]
    if missing:
        raise MeshError(f"element 'vertex': expected scalar properties x, y, z (no {missing[0]})")
    budget.check("vertices", vertex.count)
    budget.check("triangles", face.count)
    face_list = _face_list(face)
    for e in elements:
        if e.count > limits.MAX_VERTICES:
            raise MeshError(
                f"element {e.name!r}: {e.count} rows exceed the limit {limits.MAX_VERTICES}"
            )
    needed = sum(
        e.count * _min_row_bytes(e, fmt, face_list if e is face else None) for e in elements
    )
    if needed > data_bytes:
        raise MeshError(
            f"the header declares at least {needed} bytes of data, the file holds {data_bytes}"
        )


def read_ply(path: Path, budget: _Budget | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and fan-triangulated faces of a PLY file (ASCII or binary); the header
    is checked against the limits (`budget`) and the file's size before any data is read."""
    from plyfile import PlyData, PlyParseError

    budget = budget or _Budget(limits.MAX_VERTICES, limits.MAX_TRIANGLES)
    with _open_mesh(path) as f:
        fmt, elements = _ply_header(f)
        data_bytes = os.fstat(f.fileno()).st_size - f.tell()
        _check_ply_header(fmt, elements, data_bytes, budget)
        name = _face_list(next(e for e in elements if e.name == "face"))
        f.seek(0)
        try:
            ply = PlyData.read(f)
            v = ply["vertex"]
            vertices = np.stack([np.asarray(v[c], np.float64) for c in "xyz"], axis=1)
            lists = ply["face"][name]
            faces = _triangulate(lists, budget)
        except PlyParseError as err:
            raise MeshError(str(err)) from None
        except (KeyError, ValueError, IndexError, TypeError, EOFError) as err:
            raise MeshError(f"bad PLY data ({err})") from None
    if faces.size and (faces.min() < 0 or faces.max() >= len(vertices)):
        raise MeshError(f"element 'face': index out of range ({len(vertices)} vertices)")
    return vertices, faces


def _triangulate(lists, budget: _Budget) -> np.ndarray:
    lengths = np.fromiter((len(p) for p in lists), dtype=np.int64, count=len(lists))
    budget.check("triangles", int(np.maximum(lengths - 2, 0).sum()))
    if len(lists) and (lengths == 3).all():
        return np.stack(lists).astype(np.int64)
    tris: list[tuple[int, int, int]] = []
    for i, polygon in enumerate(lists):
        if len(polygon) < 3:
            raise MeshError(f"element 'face' {i}: a face needs at least 3 vertices")
        tris += _fan([int(x) for x in polygon])
    return np.asarray(tris, np.int64).reshape(-1, 3)


def degenerate(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Boolean mask of faces with (near) zero area."""
    a, b, c = (vertices[faces[:, k]] for k in range(3))
    e1, e2, e3 = b - a, c - a, c - b
    twice_area = np.linalg.norm(np.cross(e1, e2), axis=1)
    longest = np.max([np.einsum("ij,ij->i", e, e) for e in (e1, e2, e3)], axis=0)
    return ~(twice_area > DEGENERATE_RATIO * longest)


def read_mesh(
    path: Path, max_vertices: int | None = None, max_triangles: int | None = None
) -> MeshData:
    """Read an OBJ or PLY mesh of at most `max_vertices` and `max_triangles` (by default
    the scene limits); raises MeshError, or InputFileError for a path that names no
    readable regular file (a FIFO, a device, a folder)."""
    suffix = path.suffix.lower()
    if suffix not in MESH_SUFFIXES:
        raise MeshError(f"expected a .obj or .ply mesh file, got '{path.suffix}'")
    budget = _Budget(
        limits.MAX_VERTICES if max_vertices is None else max_vertices,
        limits.MAX_TRIANGLES if max_triangles is None else max_triangles,
    )
    try:
        vertices, faces = (read_obj if suffix == ".obj" else read_ply)(path, budget)
    except UnicodeDecodeError:
        raise MeshError("not UTF-8 text") from None
    if not np.isfinite(vertices).all():
        raise MeshError("vertex coordinates must be finite")
    if np.abs(vertices).max(initial=0.0) > limits.MAX_COORDINATE:
        raise MeshError(f"a vertex coordinate exceeds {limits.MAX_COORDINATE:g}")
    if len(faces) == 0:
        raise MeshError("no faces")
    bad = degenerate(vertices, faces)
    kept = faces[~bad].astype(np.int32)
    if len(kept) == 0:
        raise MeshError("every face is degenerate")
    return MeshData(vertices, kept, int(bad.sum()))
