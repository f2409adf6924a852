"""Reading what other tools write (issue 22): every format, from files another library
(or a hand encoder following the format's specification) wrote, with its channels,
alpha and transfer function; and each unreadable file refused in one line naming it."""

import numpy as np
import pytest
import tifffile
from PIL import Image

import tracer
from tests.hostile import guard
from tests.image_files import hdr_bytes, pfm_bytes, png_bytes, rgbe_bounds, write_exr
from tracer.image_read import decode_image
from tracer.srgb import srgb_decode, srgb_encode

# One 16-bit code: a 16-bit file read in full keeps its codes to this.
CODE16 = 1 / 65535
# float32 linear values encoded back to sRGB in float64: well under a 16-bit code.
ENCODE_ROUNDING = 1e-6


def rgb_codes(shape, top, seed=0):
    return (
        np.random.default_rng(seed)
        .integers(0, top + 1, shape)
        .astype(np.uint16 if top > 255 else np.uint8)
    )


# ---- PNG ----


def test_a_16_bit_grey_png_keeps_its_16_bits(tmp_path):
    # Pillow writes 16-bit grey ("I;16"); the old reader clipped it to 8 bits (0.997).
    path = tmp_path / "grey16.png"
    Image.fromarray(np.full((4, 5), 32768, np.uint16)).save(path)
    d = decode_image(path)
    np.testing.assert_allclose(srgb_encode(d.image.astype(np.float64)), 0.5, atol=CODE16)
    assert d.image.shape == (4, 5, 3) and "grey Y: copied to R, G, B" in d.notes
    assert "sRGB-encoded" in d.notes and "uint16" in d.summary


def test_a_16_bit_rgb_png_keeps_every_code(tmp_path):
    codes = rgb_codes((6, 7, 3), 65535)
    (tmp_path / "rgb16.png").write_bytes(png_bytes(codes))
    back = srgb_encode(tracer.read_image(tmp_path / "rgb16.png").astype(np.float64))
    np.testing.assert_allclose(back * 65535, codes, atol=65535 * ENCODE_ROUNDING)


@pytest.mark.parametrize("mode", ["L", "LA", "RGB", "RGBA"])
def test_8_bit_pngs_in_every_colour_type_composite_straight_alpha_over_black(tmp_path, mode):
    channels = len(mode)
    codes = rgb_codes((3, 4, channels), 255, seed=channels)
    path = tmp_path / f"{mode}.png"
    Image.fromarray(codes[..., 0] if mode == "L" else codes, mode).save(path)
    d = decode_image(path)
    colour = srgb_decode(codes[..., : 1 if channels <= 2 else 3] / 255.0)
    has_alpha = mode.endswith("A")
    alpha = codes[..., -1:] / 255.0 if has_alpha else 1.0
    np.testing.assert_allclose(d.image, np.broadcast_to(colour * alpha, (3, 4, 3)), atol=1e-6)
    assert any(n.startswith("alpha A: composited over black") for n in d.notes) == has_alpha


@pytest.mark.parametrize(("gamma", "note"), [(1.0, "linear (the file says gamma 1.0)"),
                                             (1.8, "gamma 1.8 (the file's gAMA)")])  # fmt: skip
def test_a_png_gama_chunk_is_honoured(tmp_path, gamma, note):
    codes = rgb_codes((2, 3, 3), 65535)
    (tmp_path / "g.png").write_bytes(png_bytes(codes, gamma=gamma))
    d = decode_image(tmp_path / "g.png")
    np.testing.assert_allclose(d.image, (codes / 65535.0) ** gamma, rtol=1e-5, atol=1e-7)
    assert note in d.notes


# ---- OpenEXR ----


def test_an_rgba_exr_reads_its_premultiplied_colour_as_stored(tmp_path):
    rgba = np.random.default_rng(1).uniform(0, 3, (4, 5, 4)).astype(np.float32)
    write_exr(tmp_path / "rgba.exr", {"RGBA": rgba})
    d = decode_image(tmp_path / "rgba.exr")
    np.testing.assert_array_equal(d.image, rgba[..., :3])
    assert "alpha A: ignored (premultiplied colour is already over black)" in d.notes


def test_a_half_float_exr_keeps_its_half_values(tmp_path):
    rgb = np.random.default_rng(2).uniform(0, 100, (3, 4, 3)).astype(np.float16)
    write_exr(tmp_path / "half.exr", {"RGB": rgb})
    d = decode_image(tmp_path / "half.exr")
    np.testing.assert_array_equal(d.image, rgb.astype(np.float32))
    assert "half" in d.summary and "linear" in d.notes


def _planes(seed):
    return (
        np.random.default_rng(seed).uniform(0, 1, (4, 3, 2)).astype(np.float32)
    )  # four (3, 2) planes


def test_exr_layers_and_channel_names(tmp_path):
    p = _planes(3)
    one = write_exr(tmp_path / "one.exr", {"Z": p[0], "diffuse.R": p[1], "diffuse.G": p[2],
                                             "diffuse.B": p[0]})  # fmt: skip
    d = decode_image(one)
    np.testing.assert_array_equal(d.image, np.stack([p[1], p[2], p[0]], -1))
    assert "layer 'diffuse'" in d.notes and "ignored channels: Z" in d.notes
    two = write_exr(tmp_path / "two.exr", {f"{layer}.{c}": p[i] for i, layer in
                                           enumerate(["a", "b"]) for c in "RGB"})  # fmt: skip
    with pytest.raises(ValueError, match="several layers with them .a, b.; choose one"):
        decode_image(two)
    np.testing.assert_array_equal(tracer.read_image(two, layer="b"), np.stack([p[1]] * 3, -1))
    top = write_exr(tmp_path / "top.exr", {"r": p[0], "g": p[1], "b": p[2], "a.R": p[3],
                                           "a.G": p[3], "a.B": p[3]})  # fmt: skip
    np.testing.assert_array_equal(tracer.read_image(top), np.stack(list(p[:3]), -1))


def test_a_luminance_exr_is_grey(tmp_path):
    y = _planes(4)[0]
    d = decode_image(write_exr(tmp_path / "y.exr", {"Y": y}))
    np.testing.assert_array_equal(d.image, np.stack([y] * 3, -1))


def test_a_data_window_inside_the_display_window_is_black_around(tmp_path):
    ones = np.ones((2, 3), np.float32)
    path = write_exr(tmp_path / "w.exr", {"R": ones, "G": ones, "B": ones},
                     dataWindow=((1, 1), (3, 2)), displayWindow=((0, 0), (4, 3)))  # fmt: skip
    image = tracer.read_image(path)
    assert image.shape == (4, 5, 3) and image.sum() == 18 and (image[1:3, 1:4] == 1).all()


# ---- TIFF, Radiance HDR, PFM ----


def test_a_16_bit_tiff_is_srgb_encoded(tmp_path):
    codes = rgb_codes((3, 4, 3), 65535)
    tifffile.imwrite(tmp_path / "a.tif", codes, photometric="rgb")
    back = srgb_encode(tracer.read_image(tmp_path / "a.tif").astype(np.float64))
    np.testing.assert_allclose(back * 65535, codes, atol=65535 * ENCODE_ROUNDING)


@pytest.mark.parametrize(("extra", "straight"), [("unassalpha", True), ("assocalpha", False)])
def test_a_float_tiff_is_linear_and_its_alpha_kind_is_read(tmp_path, extra, straight):
    rgba = np.random.default_rng(5).uniform(0, 2, (3, 4, 4)).astype(np.float32)
    tifffile.imwrite(tmp_path / "a.tiff", rgba, photometric="rgb", extrasamples=[extra])
    image = tracer.read_image(tmp_path / "a.tiff")
    expected = rgba[..., :3] * (rgba[..., 3:] if straight else 1)
    np.testing.assert_allclose(image, expected, rtol=1e-6)


def test_a_tiff_orientation_is_applied(tmp_path):
    rgb = np.random.default_rng(6).uniform(0, 1, (2, 3, 3)).astype(np.float32)
    # Orientation 6: the stored rows are the displayed image turned 90 degrees anticlockwise.
    tifffile.imwrite(tmp_path / "o.tif", rgb, photometric="rgb", extratags=[(274, "H", 1, 6)])
    d = decode_image(tmp_path / "o.tif")
    np.testing.assert_array_equal(d.image, np.rot90(rgb, -1))
    assert "orientation 6 applied" in d.notes


def test_only_the_first_page_of_a_tiff_is_read_and_that_is_said(tmp_path):
    path = tmp_path / "pages.tif"
    tifffile.imwrite(path, np.zeros((2, 3, 3), np.uint8), photometric="rgb")
    tifffile.imwrite(path, np.full((2, 3, 3), 255, np.uint8), photometric="rgb", append=True)
    d = decode_image(path)
    assert d.image.max() == 0 and "only its first part (subimage) is read" in d.notes


def test_a_radiance_hdr_reads_within_its_rgbe_codes(tmp_path):
    rgb = np.random.default_rng(7).uniform(0, 50, (3, 5, 3)).astype(np.float32)
    (tmp_path / "a.hdr").write_bytes(hdr_bytes(rgb))
    image = tracer.read_image(tmp_path / "a.hdr")
    low, high = rgbe_bounds(rgb)
    assert (image >= low - 1e-6).all() and (image <= high + 1e-6).all()


@pytest.mark.parametrize("little", [True, False])
@pytest.mark.parametrize("grey", [False, True])
def test_a_pfm_reads_exactly_top_row_first(tmp_path, little, grey):
    rgb = np.random.default_rng(8).uniform(0, 9, (3, 4) if grey else (3, 4, 3))
    (tmp_path / "a.pfm").write_bytes(pfm_bytes(rgb.astype(np.float32), little))
    image = tracer.read_image(tmp_path / "a.pfm")
    expected = np.stack([rgb] * 3, -1) if grey else rgb
    np.testing.assert_array_equal(image, expected.astype(np.float32))


# ---- refused, each in one line naming the file ----


def _refused(tmp_path):
    ones = np.ones((2, 2), np.float32)
    return {
        "b.jpg": (lambda p: p.write_bytes(b"\xff\xd8\xff"), "expected an image file"),
        "exr.png": (lambda p: write_exr(p, {"RGB": np.ones((2, 2, 3), np.float32)}),
                    "not a PNG file"),
        "cut.png": (lambda p: p.write_bytes(png_bytes(rgb_codes((9, 9, 3), 255))[:60]),
                    "cannot (read|decode)"),
        "z.exr": (lambda p: write_exr(p, {"Z": ones}), "has no R, G, B or Y channels"),
        "yc.exr": (lambda p: write_exr(p, {"Y": ones, "RY": ones, "BY": ones}),
                   "luminance-chroma"),
        # OpenImageIO refuses a header declaring far more than its file could hold itself.
        "big.pfm": (lambda p: p.write_bytes(b"PF\n20000 20000\n-1.0\n"),
                    "20000 x 20000 pixels|malicious header"),
        "wide.pfm": (lambda p: p.write_bytes(b"PF\n16385 1\n-1.0\n"), "16385 x 1 pixels"),
        "wide.tif": (lambda p: tifffile.imwrite(p, np.zeros((1, 16385, 3), np.uint8),
                                                photometric="rgb"), "16385 x 1 pixels"),
        "wide.hdr": (lambda p: p.write_bytes(hdr_bytes(np.ones((1, 16385, 3)))),
                     "16385 x 1 pixels"),
        "text.tif": (lambda p: p.write_text("hello"), "not a TIFF file"),
        "text.hdr": (lambda p: p.write_text("hello"), "not a Radiance HDR file"),
    }  # fmt: skip


@pytest.mark.parametrize(
    "name", ["b.jpg", "exr.png", "cut.png", "z.exr", "yc.exr", "big.pfm", "wide.pfm", "wide.hdr",
             "wide.tif", "text.tif", "text.hdr"]
)  # fmt: skip
def test_unreadable_images_are_refused_in_one_line_naming_the_file(tmp_path, name):
    write, words = _refused(tmp_path)[name]
    path = tmp_path / name
    write(path)
    with guard(), pytest.raises(ValueError, match=words) as info:
        tracer.read_image(path)
    assert str(info.value).startswith(f"{path}: ") and "\n" not in str(info.value)
