"""Image files: formats round-trip, and writes are atomic."""

import numpy as np
import pytest

import tracer
from tests.hostile import (
    SPECIAL_KINDS,
    exr_declaring,
    guard,
    npy_declaring,
    png_declaring,
    special_file,
)
from tracer.image_io import srgb_decode, srgb_encode


@pytest.mark.parametrize("suffix", [".npy", ".exr"])
def test_float_formats_keep_the_linear_values(tmp_path, suffix):
    image = np.random.default_rng(0).uniform(0, 4, (5, 7, 3)).astype(np.float32)
    tracer.write_image(image, tmp_path / f"a{suffix}")
    np.testing.assert_array_equal(tracer.read_image(tmp_path / f"a{suffix}"), image)


def test_png_is_srgb_encoded_and_clipped(tmp_path):
    image = np.array([[[0.0, 0.5, 2.0]]], dtype=np.float32)
    tracer.write_image(image, tmp_path / "a.png")
    back = tracer.read_image(tmp_path / "a.png")
    # 8-bit quantisation of the encoded value: half a code step in sRGB.
    np.testing.assert_allclose(srgb_encode(back), srgb_encode(np.clip(image, 0, 1)), atol=0.5 / 255)


def test_srgb_round_trip():
    x = np.linspace(0, 1, 101)
    np.testing.assert_allclose(srgb_decode(srgb_encode(x)), x, atol=1e-12)


def test_failed_write_leaves_the_old_file_and_no_temporary(tmp_path, monkeypatch):
    target = tmp_path / "a.npy"
    target.write_bytes(b"old")

    def broken(image, path):
        path.write_bytes(b"half")
        raise RuntimeError("disk full")

    monkeypatch.setitem(tracer.image_io._WRITERS, ".npy", broken)
    with pytest.raises(RuntimeError):
        tracer.write_image(np.zeros((2, 2, 3)), target)
    assert target.read_bytes() == b"old"
    assert [p.name for p in tmp_path.iterdir()] == ["a.npy"]


def test_an_exr_the_library_left_empty_is_an_error_not_a_file(tmp_path):
    # OpenEXR writing to a full disk by file name leaves 0 bytes and reports nothing.
    from tracer.image_io import _check_exr_written

    empty = tmp_path / "empty.exr"
    empty.write_bytes(b"")
    with pytest.raises(OSError, match="not written whole"):
        _check_exr_written(empty, (2, 2, 3))
    whole = tmp_path / "whole.exr"
    tracer.write_image(np.zeros((2, 2, 3)), whole)
    _check_exr_written(whole, (2, 2, 3))


# ---- hostile images (issue 20): special files and declared-huge headers, refused before
# any pixel is decoded ----


@pytest.mark.parametrize("kind", SPECIAL_KINDS)
@pytest.mark.parametrize("suffix", [".png", ".exr", ".npy"])
def test_a_special_file_as_image_is_refused(tmp_path, kind, suffix):
    path = special_file(kind, tmp_path / f"a{suffix}")
    with guard(), pytest.raises(ValueError, match="expected a regular file"):
        tracer.read_image(path)


@pytest.mark.parametrize(
    ("name", "write", "words"),
    [
        ("a.png", lambda p: p.write_bytes(png_declaring(12000, 12000)), "12000 x 12000 pixels"),
        ("b.png", lambda p: p.write_bytes(png_declaring(20000, 20000)), "20000 x 20000 pixels"),
        ("a.npy", lambda p: p.write_bytes(npy_declaring((10**5, 10**5, 3))), "100000 x 100000"),
        ("b.npy", lambda p: p.write_bytes(npy_declaring((4, 4, 3))), "holds 0 bytes of data"),
        ("c.npy", lambda p: p.write_bytes(npy_declaring((4, 4, 3), "|O")), "expected a float"),
        ("a.exr", lambda p: exr_declaring(p, 16385, 1), "16385 x 1 pixels .data window"),
        # OpenImageIO refuses a header declaring far more than its file could hold itself.
        (
            "b.exr",
            lambda p: exr_declaring(p, 20000, 20000),
            "20000 x 20000 pixels|malicious header",
        ),
        ("t.exr", lambda p: p.write_text("not an image"), "not an OpenEXR file"),
        ("t.png", lambda p: p.write_text("not an image"), "not a PNG file"),
    ],
)
def test_image_headers_are_checked_before_decoding(tmp_path, name, write, words):
    path = tmp_path / name
    write(path)
    with guard(), pytest.raises(ValueError, match=words) as info:
        tracer.read_image(path)
    assert str(info.value).startswith(str(path)) and "\n" not in str(info.value)
