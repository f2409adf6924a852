"""The command line against bad inputs and arguments (issue 20): every one is exit 2
with one line on stderr naming the file or the option, and nothing hangs."""

from pathlib import Path

import numpy as np
import pytest

from harness.cli import main
from tests.hostile import guard, png_declaring, special_file

SCENE = Path(__file__).parents[2] / "scenes" / "sphere-one-light.toml"


def one_error_line(capsys) -> str:
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    return err.strip()


def test_validate_checks_every_file_and_names_each_bad_one(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text(SCENE.read_text().replace("radius = 1.0", "radius = -1.0"))
    fifo = special_file("fifo", tmp_path / "fifo.toml")
    with guard():
        status = main(["validate", str(bad), str(SCENE), str(fifo), str(SCENE)])
    out, err = capsys.readouterr()
    assert status == 2
    assert out.splitlines() == [f"ok {SCENE}", f"ok {SCENE}"]
    lines = err.splitlines()
    assert len(lines) == 2
    assert lines[0].startswith(f"tracer: error: {bad}: objects[0].radius")
    assert lines[1] == f"tracer: error: {fifo}: is a FIFO (named pipe), expected a regular file"
    assert main(["validate", str(SCENE), str(SCENE)]) == 0


@pytest.mark.parametrize("spp", ["0", "-1", "3", "20000"])
def test_bench_refuses_spp_that_is_not_a_square_in_range(capsys, spp):
    assert main(["bench", str(SCENE), "--spp", "4", spp]) == 2
    assert one_error_line(capsys) == (
        f"tracer: error: --spp: expected a perfect square (n x n strata) in [1, 16384], got {spp}"
    )


def test_export_refuses_an_spp_mitsuba_cannot_stratify(tmp_path, capsys):
    out = tmp_path / "s.xml"
    assert main(["export", str(SCENE), "-o", str(out), "--spp", "3"]) == 2
    assert "--spp: expected a perfect square" in one_error_line(capsys)
    assert not out.exists()


def compare_inputs(tmp_path: Path) -> dict[str, tuple[Path, str]]:
    (tmp_path / "text.exr").write_text("hello")
    (tmp_path / "folder.exr").mkdir()
    (tmp_path / "bomb.png").write_bytes(png_declaring(12000, 12000))
    return {
        "missing": (tmp_path / "missing.exr", "cannot read: No such file or directory"),
        "text": (tmp_path / "text.exr", "not an OpenEXR file (no OpenEXR magic number)"),
        "folder": (tmp_path / "folder.exr", "is a directory, expected a regular file"),
        "fifo": (special_file("fifo", tmp_path / "f.npy"), "is a FIFO"),
        "zero": (special_file("zero", tmp_path / "z.npy"), "is a character device"),
        "bomb": (tmp_path / "bomb.png", "declares 12000 x 12000 pixels, beyond the image limits"),
    }


@pytest.mark.parametrize("which", ["missing", "text", "folder", "fifo", "zero", "bomb"])
def test_compare_refuses_unreadable_images_with_one_line(tmp_path, capsys, which):
    good = tmp_path / "good.npy"
    np.save(good, np.zeros((4, 4, 3), np.float32))
    path, words = compare_inputs(tmp_path)[which]
    with guard():
        assert main(["compare", str(path), str(good)]) == 2
    line = one_error_line(capsys)
    assert line.startswith(f"tracer: error: {path}: ") and words in line


def test_compare_of_images_under_3_pixels_works(tmp_path, capsys):
    a, b = tmp_path / "a.npy", tmp_path / "b.npy"
    np.save(a, np.full((2, 1, 3), 0.5, np.float32))
    np.save(b, np.full((2, 1, 3), 0.5, np.float32))
    assert main(["compare", str(a), str(b)]) == 0
    assert "SSIM          1.000000" in capsys.readouterr().out
