"""Reading triangle meshes: OBJ (parsed here) and PLY (the `plyfile` library).

PLY comes in ASCII and binary little- and big-endian; plyfile reads all three
and is small and well kept, so it is used rather than a parser of our own.
OBJ is a line format simple enough to parse here, which lets an error name
its line. Polygons are triangulated as fans, vertex normals and texture
coordinates are ignored (flat shading with the file's winding), and
degenerate triangles are dropped and counted.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import limits

MESH_SUFFIXES = (".obj", ".ply")
# Twice a triangle's area against its longest edge squared: below this it has
# no usable normal (collinear or repeated vertices), the same test as the loader's.
DEGENERATE_RATIO = 1e-12
# OBJ keywords that carry nothing the flat-shaded model uses.
_OBJ_IGNORED = {"vn", "vt", "vp", "o", "g", "s", "usemtl", "mtllib", "l", "p", "cstype", "deg"}


class MeshError(ValueError):
    """A mesh file that cannot be read; the message names the line or element."""


@dataclass(frozen=True, eq=False)
class MeshData:
    vertices: np.ndarray  # float64 (N, 3)
    faces: np.ndarray  # int32 (M, 3), degenerate triangles removed
    dropped: int  # degenerate triangles removed


def _fan(polygon: list[int]) -> list[tuple[int, int, int]]:
    return [(polygon[0], polygon[i], polygon[i + 1]) for i in range(1, len(polygon) - 1)]


def _obj_index(token: str, count: int, line: int) -> int:
    try:
        i = int(token.split("/", 1)[0])
    except ValueError:
        raise MeshError(f"line {line}: bad face index '{token}'") from None
    if i == 0 or not -count <= i <= count:
        raise MeshError(f"line {line}: face index {i} out of range ({count} vertices so far)")
    return i - 1 if i > 0 else count + i  # negative indices count back from the last vertex


def read_obj(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and fan-triangulated faces of an OBJ file."""
    vertices: list[tuple[float, float, float]] = []
    faces: list[tuple[int, int, int]] = []
    with open(path, encoding="utf-8", errors="strict") as f:
        for number, raw in enumerate(f, start=1):
            parts = raw.split("#", 1)[0].split()
            if not parts:
                continue
            key, args = parts[0], parts[1:]
            if key == "v":
                try:
                    x, y, z = (float(a) for a in args[:3])
                except ValueError:
                    raise MeshError(f"line {number}: expected 3 numbers after 'v'") from None
                if len(args) < 3:
                    raise MeshError(f"line {number}: expected 3 numbers after 'v'")
                vertices.append((x, y, z))
            elif key == "f":
                if len(args) < 3:
                    raise MeshError(f"line {number}: a face needs at least 3 vertices")
                polygon = [_obj_index(a, len(vertices), number) for a in args]
                faces += _fan(polygon)
                if len(faces) > limits.MAX_TRIANGLES:
                    raise MeshError(f"more than {limits.MAX_TRIANGLES} triangles (the limit)")
            elif key not in _OBJ_IGNORED:
                raise MeshError(f"line {number}: unknown OBJ statement '{key}'")
    return np.asarray(vertices, np.float64).reshape(-1, 3), np.asarray(faces, np.int64).reshape(
        -1, 3
    )


def _ply_header_counts(path: Path) -> dict[str, int]:
    """Element counts from a PLY header, read before any data is allocated."""
    counts: dict[str, int] = {}
    with open(path, "rb") as f:
        if f.readline().strip() != b"ply":
            raise MeshError("not a PLY file (no 'ply' magic line)")
        for _ in range(10_000):  # a header is a few lines; this bounds a hostile one
            line = f.readline()
            if not line:
                raise MeshError("PLY header has no end_header")
            words = line.split()
            if words[:1] == [b"element"] and len(words) == 3:
                try:
                    counts[words[1].decode("ascii", "replace")] = int(words[2])
                except ValueError:
                    raise MeshError(f"bad element line in header: {line!r}") from None
            if words[:1] == [b"end_header"]:
                return counts
    raise MeshError("PLY header too long")


def read_ply(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and fan-triangulated faces of a PLY file (ASCII or binary)."""
    from plyfile import PlyData, PlyParseError

    counts = _ply_header_counts(path)
    if counts.get("face", 0) > limits.MAX_TRIANGLES:
        raise MeshError(f"{counts['face']} faces exceed the limit {limits.MAX_TRIANGLES}")
    if "vertex" not in counts or "face" not in counts:
        raise MeshError("expected 'vertex' and 'face' elements")
    try:
        ply = PlyData.read(str(path))
        v = ply["vertex"]
        vertices = np.stack([np.asarray(v[c], np.float64) for c in "xyz"], axis=1)
        face = ply["face"]
        name = next(p.name for p in face.properties if p.name in ("vertex_indices", "vertex_index"))
        lists = face[name]
    except PlyParseError as err:
        raise MeshError(str(err)) from None
    except (KeyError, ValueError, StopIteration) as err:
        raise MeshError(f"expected vertex x, y, z and face vertex_indices ({err})") from None
    faces = _triangulate(lists)
    if faces.size and (faces.min() < 0 or faces.max() >= len(vertices)):
        raise MeshError(f"element 'face': index out of range ({len(vertices)} vertices)")
    return vertices, faces


def _triangulate(lists) -> np.ndarray:
    lengths = np.fromiter((len(p) for p in lists), dtype=np.int64, count=len(lists))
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


def read_mesh(path: Path) -> MeshData:
    """Read an OBJ or PLY mesh; raises MeshError (or OSError) on a bad file."""
    suffix = path.suffix.lower()
    if suffix not in MESH_SUFFIXES:
        raise MeshError(f"expected a .obj or .ply mesh file, got '{path.suffix}'")
    try:
        vertices, faces = read_obj(path) if suffix == ".obj" else read_ply(path)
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
