"""Mesh files: OBJ and PLY (ASCII, binary little and big endian), errors, limits, paths."""

import warnings
from pathlib import Path

import numpy as np
import pytest

import tracer
from harness import meshgen
from tests.hostile import guard, special_file
from tracer.mesh_io import MeshError, read_mesh

from .conftest import scene_text

SCENES = Path(__file__).parents[2] / "scenes"

QUAD_OBJ = """# a unit quad as one polygon, then a triangle by negative indices
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
vn 0 0 1
vt 0 0
f 1/1/1 2/1/1 3/1/1 4/1/1
f -4 -3 -1
"""


def test_obj_polygons_are_fans_and_negative_indices_count_back(tmp_path):
    path = tmp_path / "q.obj"
    path.write_text(QUAD_OBJ)
    mesh = read_mesh(path)
    assert mesh.faces.tolist() == [[0, 1, 2], [0, 2, 3], [0, 1, 3]]
    assert mesh.vertices.shape == (4, 3) and mesh.dropped == 0


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("v 0 0\n", "line 1: expected 3 numbers after 'v'"),
        ("v 0 0 0\nv 1 0 0\nf 1 2\n", "line 3: a face needs at least 3 vertices"),
        ("v 0 0 0\nf 1 2 3\n", "line 2: face index 2 out of range"),
        ("v 0 0 0\nfrob 1\n", "line 2: unknown OBJ statement 'frob'"),
        ("v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "finite"),
    ],
)
def test_obj_errors_name_the_line(tmp_path, text, words):
    path = tmp_path / "bad.obj"
    path.write_text(text)
    with pytest.raises(MeshError, match=words):
        read_mesh(path)


def test_degenerate_triangles_are_dropped_and_counted(tmp_path):
    path = tmp_path / "d.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 2 4\nf 1 1 3\n")
    mesh = read_mesh(path)
    assert mesh.faces.tolist() == [[0, 1, 2]] and mesh.dropped == 2


def ply_ascii(vertices, faces) -> str:
    head = "\n".join(
        [
            "ply",
            "format ascii 1.0",
            f"element vertex {len(vertices)}",
            *(f"property float {c}" for c in "xyz"),
            f"element face {len(faces)}",
            "property list uchar int vertex_indices",
            "end_header\n",
        ]
    )
    body = "".join(f"{x} {y} {z}\n" for x, y, z in vertices)
    body += "".join(f"{len(f)} " + " ".join(map(str, f)) + "\n" for f in faces)
    return head + body


def test_ply_ascii_and_both_binary_orders_agree(tmp_path):
    v, f = meshgen.icosphere(1)
    (tmp_path / "a.ply").write_text(ply_ascii(v.astype(np.float32), f))
    (tmp_path / "le.ply").write_bytes(meshgen.ply_bytes(v, f, "<"))
    (tmp_path / "be.ply").write_bytes(meshgen.ply_bytes(v, f, ">"))
    meshes = [read_mesh(tmp_path / n) for n in ("a.ply", "le.ply", "be.ply")]
    for m in meshes[1:]:
        np.testing.assert_array_equal(m.faces, meshes[0].faces)
        np.testing.assert_allclose(m.vertices, meshes[0].vertices, rtol=1e-6)


def test_ply_polygons_are_triangulated(tmp_path):
    path = tmp_path / "q.ply"
    path.write_text(ply_ascii([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)], [(0, 1, 2, 3)]))
    assert read_mesh(path).faces.tolist() == [[0, 1, 2], [0, 2, 3]]


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("plx\n", "not a PLY file"),
        ("ply\nformat ascii 1.0\nelement vertex 1\n", "no end_header"),
        (ply_ascii([(0, 0, 0)], [(0, 1, 2)]), "index out of range"),
    ],
)
def test_ply_errors(tmp_path, text, words):
    path = tmp_path / "bad.ply"
    path.write_text(text)
    with pytest.raises(MeshError, match=words):
        read_mesh(path)


def test_ply_face_count_is_refused_from_the_header(tmp_path, monkeypatch):
    monkeypatch.setattr(tracer.limits, "MAX_TRIANGLES", 10)
    path = tmp_path / "big.ply"
    path.write_bytes(meshgen.ply_bytes(*meshgen.icosphere(1)))
    with pytest.raises(MeshError, match="exceed the limit 10"):
        read_mesh(path)


def test_committed_meshes_are_what_the_generator_makes(tmp_path):
    written = meshgen.write_scene_meshes(tmp_path)
    for path in written:
        name = path.relative_to(tmp_path)
        assert path.read_bytes() == (SCENES / name).read_bytes(), name


def test_icosphere_is_closed_and_wound_outward():
    v, f = meshgen.icosphere(2)
    edges = np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    assert (counts == 2).all()  # every edge shared by exactly two faces
    n = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    assert (np.einsum("ij,ij->i", n, v[f].mean(axis=1)) > 0).all()


def mesh_scene(tmp_path, file: str, allow_outside=False):
    body = f"""
    [materials.m]
    color = [0.5, 0.5, 0.5]
    [[lights]]
    position = [0, 5, -5]
    intensity = 10
    [[objects]]
    type = "mesh"
    file = "{file}"
    material = "m"
    """
    path = tmp_path / "scene.toml"
    path.write_text(scene_text(body))
    return tracer.load_scene(path, allow_outside=allow_outside)


def test_mesh_paths_stay_in_the_scene_folder(tmp_path):
    outside = tmp_path / "outside.obj"
    outside.write_text(QUAD_OBJ)
    inner = tmp_path / "inner"
    inner.mkdir()
    (inner / "scene.toml").write_text("")
    with pytest.raises(tracer.SceneError, match=r"objects\[0\]\.file: '../outside.obj' leaves"):
        mesh_scene(inner, "../outside.obj")
    assert mesh_scene(inner, "../outside.obj", allow_outside=True).objects[0].faces.shape == (3, 3)


def test_non_mesh_and_missing_files_are_refused(tmp_path):
    (tmp_path / "secret.txt").write_text("v 0 0 0\n")
    with pytest.raises(tracer.SceneError, match="expected a .obj or .ply mesh file"):
        mesh_scene(tmp_path, "secret.txt")
    with pytest.raises(tracer.SceneError, match="none.obj: cannot read: No such file"):
        mesh_scene(tmp_path, "none.obj")


def test_loader_warns_about_dropped_triangles(tmp_path):
    (tmp_path / "d.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 2 4\n")
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        scene = mesh_scene(tmp_path, "d.obj")
    assert scene.objects[0].dropped == 1
    assert any("dropped 1 degenerate triangles" in str(w.message) for w in seen)


# ---- hostile meshes (issue 20): refused from headers or bounded reads, one line each ----

PLY_HEAD = "ply\nformat {fmt} 1.0\n{elements}end_header\n"
VERTEX = "element vertex {n}\nproperty float x\nproperty float y\nproperty float z\n"
FACE = "element face {n}\nproperty list uchar int vertex_indices\n"
TRI_DATA = b"0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"


def ply(elements: str, data: bytes = TRI_DATA, fmt: str = "ascii") -> bytes:
    return PLY_HEAD.format(fmt=fmt, elements=elements).encode() + data


def test_a_special_file_as_mesh_is_refused(tmp_path):
    special_file("fifo", tmp_path / "m.obj")
    with guard(), pytest.raises(tracer.SceneError, match="m.obj: is a FIFO"):
        mesh_scene(tmp_path, "m.obj")
    (tmp_path / "d.ply").mkdir()
    with guard(), pytest.raises(tracer.SceneError, match="d.ply: is a directory"):
        mesh_scene(tmp_path, "d.ply")
    for reader in (tracer.mesh_io.read_obj, tracer.mesh_io.read_ply):
        with guard(), pytest.raises(ValueError, match="is a character device"):
            reader(Path("/dev/zero"))


def test_a_nul_in_a_mesh_path_is_one_line(tmp_path):
    with pytest.raises(tracer.SceneError, match=r"'a\\x00b.obj': the file name contains a NUL"):
        mesh_scene(tmp_path, "a\\u0000b.obj")


PLY_BOMBS = [
    ("2^31 vertices", ply(VERTEX.format(n=2**31) + FACE.format(n=1)), "2147483648 vertices exceed"),
    ("1e20 faces", ply(VERTEX.format(n=3) + FACE.format(n=10**20)), "triangles exceed the limit"),
    ("count of 40 digits", ply(VERTEX.format(n=10**39) + FACE.format(n=1)), "count of 40 digits"),
    (
        "scalar vertex_indices",
        ply(VERTEX.format(n=3) + "element face 1\nproperty int vertex_indices\n"),
        "must be a list property",
    ),
    (
        "float face indices",
        ply(VERTEX.format(n=3) + "element face 1\nproperty list uchar float vertex_indices\n"),
        "vertex_indices must be integers, got float",
    ),
    (
        "rows the file cannot hold",
        ply(VERTEX.format(n=4_000_000) + FACE.format(n=1), b"\0" * 64, "binary_little_endian"),
        "declares at least 48000013 bytes of data, the file holds 64",
    ),
    (
        "5000 properties a vertex",
        ply(
            "element vertex 1000\n"
            + "property double p\n" * 5000
            + "property float x\nproperty float y\nproperty float z\n"
            + FACE.format(n=1)
        ),
        "declares at least",
    ),
]


@pytest.mark.parametrize(("what", "data", "words"), PLY_BOMBS, ids=[b[0] for b in PLY_BOMBS])
def test_ply_headers_are_checked_before_plyfile_reads(tmp_path, monkeypatch, what, data, words):
    import plyfile

    def never(*args, **kwargs):
        raise AssertionError("plyfile read the data of a header that should be refused")

    monkeypatch.setattr(plyfile.PlyData, "read", never)
    path = tmp_path / "bomb.ply"
    path.write_bytes(data)
    with guard(), pytest.raises(MeshError, match=words):
        read_mesh(path)


def test_non_integral_ascii_face_indices_are_refused(tmp_path):
    path = tmp_path / "f.ply"
    path.write_bytes(
        ply(VERTEX.format(n=3) + FACE.format(n=1), TRI_DATA.replace(b" 1 2", b" 1.5 2"))
    )
    with pytest.raises(MeshError, match="malformed input"):
        read_mesh(path)


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("v 1_0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "line 1: expected 3 numbers after 'v'"),
        ("v \u0661 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "line 1: expected 3 numbers"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 \u0663\n", "line 4: bad face index"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0_3\n", "line 4: bad face index"),
        ("v " + "1" * 70_000 + " 0 0\n", "line 1: longer than 65536 characters"),
    ],
    ids=["1_0", "arabic digit", "arabic index", "index 0_3", "long line"],
)
def test_obj_numbers_are_ascii_decimal_and_lines_bounded(tmp_path, text, words):
    path = tmp_path / "n.obj"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(MeshError, match=words):
        read_mesh(path)


def test_obj_vertices_are_refused_at_the_limit_while_streaming(tmp_path, monkeypatch):
    monkeypatch.setattr(tracer.limits, "MAX_VERTICES", 3)
    path = tmp_path / "v.obj"
    path.write_text("v 0 0 0\n" * 4 + "f 1 2 3\n")
    with pytest.raises(MeshError, match="4 vertices exceed the limit 3"):
        read_mesh(path)
    ply_path = tmp_path / "v.ply"
    ply_path.write_bytes(ply(VERTEX.format(n=4) + FACE.format(n=1), b"0 0 0\n" + TRI_DATA))
    with pytest.raises(MeshError, match="4 vertices exceed the limit 3"):
        read_mesh(ply_path)


def many_references(tmp_path, name: str, count: int) -> Path:
    body = scene_text(
        "[materials.m]\ncolor = [0.5, 0.5, 0.5]\n[[lights]]\nposition = [0, 5, -5]\nintensity = 1\n"
        + f'[[objects]]\ntype = "mesh"\nfile = "{name}"\nmaterial = "m"\n' * count
    )
    path = tmp_path / "many.toml"
    path.write_text(body)
    return path


def test_a_mesh_named_many_times_is_read_once_and_counted_each_time(tmp_path, monkeypatch):
    (tmp_path / "ico.ply").write_bytes(meshgen.ply_bytes(*meshgen.icosphere(1)))  # 80 triangles
    reads = []
    real = tracer.loader.read_mesh
    monkeypatch.setattr(
        tracer.loader, "read_mesh", lambda *a, **k: reads.append(1) or real(*a, **k)
    )
    scene = tracer.load_scene(many_references(tmp_path, "ico.ply", 5))
    assert len(scene.objects) == 5 and len(reads) == 1
    monkeypatch.setattr(tracer.limits, "MAX_TRIANGLES", 200)
    with pytest.raises(tracer.SceneError, match=r"objects\[2\].file: ico.ply: the scene's meshes"):
        tracer.load_scene(many_references(tmp_path, "ico.ply", 40))
    assert len(reads) == 2


def test_a_second_mesh_gets_only_what_the_first_left(tmp_path, monkeypatch):
    (tmp_path / "a.ply").write_bytes(meshgen.ply_bytes(*meshgen.icosphere(1)))
    (tmp_path / "b.ply").write_bytes(meshgen.ply_bytes(*meshgen.icosphere(1)))
    monkeypatch.setattr(tracer.limits, "MAX_TRIANGLES", 100)
    text = many_references(tmp_path, "a.ply", 1).read_text()
    (tmp_path / "two.toml").write_text(
        text + text[text.index("[[objects]]") :].replace("a.ply", "b.ply")
    )
    with pytest.raises(
        tracer.SceneError, match="80 triangles exceed the limit 100 of the scene's 20"
    ):
        tracer.load_scene(tmp_path / "two.toml")


def test_a_mesh_file_beyond_the_byte_limit_is_refused_before_reading(tmp_path, monkeypatch):
    monkeypatch.setattr(tracer.limits, "MAX_MESH_BYTES", 100)
    for name, data in (("c.obj", "# comment\n" * 11), ("c.ply", "ply\n" + "comment x\n" * 11)):
        (tmp_path / name).write_text(data)
        with pytest.raises(MeshError, match=f"{len(data)} bytes exceed the limit 100"):
            read_mesh(tmp_path / name)
