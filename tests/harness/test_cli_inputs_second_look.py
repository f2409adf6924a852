"""Hostile inputs a stranger's second look found past the first fixes (issue 20): each
is exit 2 with one line (never exit 3), prints names quoted, and leaves no folder."""

from __future__ import annotations

import shutil
import warnings
from pathlib import Path

import numpy as np

from harness.cli import main
from tests.harness.test_cli_inputs import one_error_line
from tests.hostile import guard, png_declaring

REPO = Path(__file__).parents[2]
SCENE = REPO / "scenes" / "sphere-one-light.toml"


def test_a_hex_integer_past_pythons_digit_limit_is_one_line(tmp_path, capsys):
    scene = tmp_path / "big.toml"
    scene.write_text(SCENE.read_text().replace("spp = 256", "spp = 0x" + "f" * 3580))
    with guard():
        assert main(["validate", str(scene)]) == 2
    assert "render.spp" in one_error_line(capsys)


def _gates_file(tmp_path: Path, value: str) -> Path:
    path = tmp_path / "gates.toml"
    path.write_text(f"[gate]\nssim_min = {value}\n")
    return path


def _two_images(tmp_path: Path) -> tuple[Path, Path]:
    a, b = tmp_path / "a.npy", tmp_path / "b.npy"
    np.save(a, np.full((4, 4, 3), 0.5, np.float32))
    np.save(b, np.full((4, 4, 3), 0.5, np.float32))
    return a, b


def test_a_gates_file_nested_deeply_is_one_line(tmp_path, capsys):
    gates = _gates_file(tmp_path, "[" * 500 + "]" * 500)
    a, b = _two_images(tmp_path)
    with guard():
        assert main(["compare", str(a), str(b), "--gates", str(gates)]) == 2
    assert str(gates) in one_error_line(capsys)


def test_a_gates_file_number_past_a_double_is_one_line(tmp_path, capsys):
    gates = _gates_file(tmp_path, "9" * 400)
    a, b = _two_images(tmp_path)
    assert main(["compare", str(a), str(b), "--gates", str(gates)]) == 2
    assert "gate.ssim_min: expected a finite number" in one_error_line(capsys)


def test_a_mesh_transform_that_overflows_prints_only_its_error(tmp_path, capsys):
    shutil.copytree(REPO / "scenes" / "meshes", tmp_path / "meshes")
    text = (REPO / "scenes" / "mesh-icosphere.toml").read_text()
    huge = "transform = [[1e308, 0, 0, 0], [0, 1e308, 0, 0], [0, 0, 1e308, 0], [0, 0, 0, 1]]"
    assert 'type = "mesh"\n' in text
    (tmp_path / "m.toml").write_text(text.replace('type = "mesh"\n', f'type = "mesh"\n{huge}\n'))
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # numpy's overflow warning would reach stderr
        assert main(["validate", str(tmp_path / "m.toml")]) == 2
    assert "transform" in one_error_line(capsys)


def test_compare_prints_image_names_quoted(tmp_path, capsys):
    a, b = _two_images(tmp_path)
    hostile = tmp_path / "img\x1b]0;title\a.npy"
    a.rename(hostile)
    assert main(["compare", str(hostile), str(b)]) == 0
    out = capsys.readouterr().out
    assert "\x1b" not in out and "\a" not in out


def test_compare_refuses_images_of_two_sizes_before_decoding_either(tmp_path, capsys):
    big = tmp_path / "big.png"
    big.write_bytes(png_declaring(4000, 4000))  # its data is a row's start: undecodable
    _, small = _two_images(tmp_path)
    with guard():
        assert main(["compare", str(big), str(small)]) == 2
    assert "is 4000 x 4000 pixels but" in one_error_line(capsys)


def test_a_refused_run_leaves_no_folder_it_created(tmp_path, capsys):
    fresh = tmp_path / "fresh"
    report_json = ["--report", str(fresh), "--json", str(fresh / "results.json")]
    assert main(["conform", str(SCENE), *report_json]) == 2
    render = ["render", str(SCENE), "-o", str(tmp_path / "a" / "b" / "o.png"), "--timeout", "1e-6"]
    assert main(render) == 124
    assert sorted(p.name for p in tmp_path.iterdir()) == []


def test_a_folder_that_was_there_stays_even_when_empty(tmp_path, capsys):
    kept = tmp_path / "kept"
    kept.mkdir()
    assert main(["render", str(SCENE), "-o", str(kept / "o.png"), "--timeout", "1e-6"]) == 124
    assert kept.is_dir() and not any(kept.iterdir())


def test_a_mesh_link_to_a_device_is_named_for_what_it_is(tmp_path, capsys):
    text = (REPO / "scenes" / "mesh-torus.toml").read_text()
    assert "meshes/torus.obj" in text
    (tmp_path / "zero.ply").symlink_to("/dev/zero")
    (tmp_path / "s.toml").write_text(text.replace("meshes/torus.obj", "zero.ply"))
    with guard():
        assert main(["validate", "--allow-outside", str(tmp_path / "s.toml")]) == 2
    assert "zero.ply: is a character device, expected a regular file" in one_error_line(capsys)


def test_an_error_quoting_a_huge_value_stays_a_readable_line(tmp_path, capsys):
    a, b = _two_images(tmp_path)
    assert main(["compare", str(a), str(b), "--gate", "ssim>=" + "9" * 5000 + "x"]) == 2
    line = one_error_line(capsys)
    assert len(line) < 800 and line.startswith("tracer: error: --gate")
    assert "characters ...]" in line
