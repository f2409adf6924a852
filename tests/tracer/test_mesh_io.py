"""Mesh files: OBJ and PLY (ASCII, binary little and big endian), errors, limits, paths."""

import warnings
from pathlib import Path

import numpy as np
import pytest

import tracer
from harness import meshgen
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
    with pytest.raises(tracer.SceneError, match="cannot read 'none.obj'"):
        mesh_scene(tmp_path, "none.obj")


def test_loader_warns_about_dropped_triangles(tmp_path):
    (tmp_path / "d.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 2 4\n")
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        scene = mesh_scene(tmp_path, "d.obj")
    assert scene.objects[0].dropped == 1
    assert any("dropped 1 degenerate triangles" in str(w.message) for w in seen)
