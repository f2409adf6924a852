"""`tracer compare` (issue 22): images other tools write, FLIP beside SSIM and Delta E,
user gates, difference images and a JSON verdict; every bad input one line, exit 2."""

import json

import numpy as np
import pytest
from PIL import Image

from harness.cli import main
from harness.compare_gates import FIGURES, combine, default_gates, parse_gate
from harness.errors import UsageError
from harness.flip import flip_map
from harness.output_dir import MANIFEST
from tests.hostile import guard
from tests.image_files import write_exr
from tracer.srgb import srgb_decode

# A smooth test image: SSIM and FLIP see structure, not noise.
_Y, _X = np.mgrid[0:24, 0:32] / 32.0
SMOOTH = np.stack([0.2 + 0.5 * _X, 0.3 + 0.4 * _Y, 0.25 + 0.2 * _X * _Y], -1).astype(np.float32)


def one_error_line(capsys) -> str:
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    return err.strip()


def npy(path, image):
    np.save(path, np.asarray(image, np.float32))
    return str(path)


def test_an_rgba_exr_compares_with_its_rgb_twin(tmp_path, capsys):
    rgba = np.dstack([SMOOTH, np.ones(SMOOTH.shape[:2], np.float32)])
    a = write_exr(tmp_path / "rgba.exr", {"RGBA": rgba})
    assert main(["compare", str(a), npy(tmp_path / "b.npy", SMOOTH)]) == 0
    out = capsys.readouterr().out
    assert f"A: {a}: 32 x 24 OpenEXR R,G,B,A float; linear; alpha A: ignored" in out
    assert "SSIM          1.000000" in out and out.rstrip().endswith("PASS")


def test_layer_names_a_multi_layer_render_beside_a_plain_reference(tmp_path, capsys):
    planes = {f"beauty.{c}": SMOOTH[..., i] for i, c in enumerate("RGB")}
    planes |= {f"albedo.{c}": 0.5 * SMOOTH[..., i] for i, c in enumerate("RGB")}
    layered = write_exr(tmp_path / "layers.exr", planes)
    plain = write_exr(tmp_path / "ref.exr", {c: SMOOTH[..., i] for i, c in enumerate("RGB")})
    assert main(["compare", str(layered), str(plain)]) == 2  # which layer? it must be said
    assert "choose one with --layer" in one_error_line(capsys)
    assert main(["compare", str(layered), str(plain), "--layer", "beauty"]) == 0
    out = capsys.readouterr().out
    assert "layer 'beauty'" in out.splitlines()[0] and "layer '" not in out.splitlines()[1]
    assert main(["compare", str(layered), str(plain), "--layer", "beuaty"]) == 2
    assert (
        "no layer 'beuaty' with R, G, B or Y channels (layers that have them: albedo, beauty)"
        in (one_error_line(capsys))
    )
    assert main(["compare", str(plain), str(plain), "--layer", "beauty"]) == 2
    assert "--layer beauty: neither" in one_error_line(capsys)


def test_a_16_bit_grey_png_compares_at_16_bits(tmp_path, capsys):
    # Before: clipped to 8 bits, this read as white (Delta E mean 47, exit 1).
    png = tmp_path / "g16.png"
    Image.fromarray(np.full((24, 32), 32768, np.uint16)).save(png)
    grey = np.full((24, 32, 3), srgb_decode(32768 / 65535), np.float32)
    assert main(["compare", str(png), npy(tmp_path / "b.npy", grey)]) == 0
    assert "Delta E mean  0.00000" in capsys.readouterr().out


def test_json_holds_every_figure_the_gates_and_the_verdict(tmp_path, capsys):
    a, b = npy(tmp_path / "a.npy", SMOOTH * 1.03), npy(tmp_path / "b.npy", SMOOTH)
    out = tmp_path / "r.json"
    status = main(["compare", a, b, "--json", str(out), "--gate", "flip<=0.5"])
    record = json.loads(out.read_text())
    assert record["schema"] == "tracer-compare" and record["schema_version"] == 1
    assert set(record["figures"]) == set(FIGURES) and record["figures"]["flip"] > 0
    assert record["passed"] is (status == 0) is False  # 3% brighter: Delta E mean > 0.05
    gates = {(g["figure"], g["source"]): g["passed"] for g in record["gates"]}
    assert gates == {("ssim", "default"): True, ("delta_e_mean", "default"): False,
                     ("delta_e_p99", "default"): True, ("flip", "--gate"): True}  # fmt: skip
    assert "Delta E mean" in record["failures"][0]


def test_user_gates_replace_the_default_on_their_figure(tmp_path, capsys):
    a, b = npy(tmp_path / "a.npy", SMOOTH * 1.03), npy(tmp_path / "b.npy", SMOOTH)
    assert main(["compare", a, b]) == 1
    assert main(["compare", a, b, "--de-mean-max", "5", "--de-p99-max", "5"]) == 0
    assert main(["compare", a, b, "--gate", "delta_e_mean<=5", "--gate", "delta_e_p99<=5"]) == 0
    assert main(["compare", a, b, "--no-default-gates", "--flip-max", "1e-6"]) == 1
    last = capsys.readouterr().out.splitlines()[-1]  # only the FLIP gate, and it fails
    assert last.startswith("FAIL: FLIP mean ") and last.endswith(" > 1e-06") and ";" not in last


def test_a_gates_file(tmp_path, capsys):
    a, b = npy(tmp_path / "a.npy", SMOOTH * 1.03), npy(tmp_path / "b.npy", SMOOTH)
    good = tmp_path / "g.toml"
    good.write_text("[gate]\ndelta_e_mean_max = 5.0\ndelta_e_p99_max = 5\nflip_max = 0.5\n")
    assert main(["compare", a, b, "--gates", str(good)]) == 0
    none = tmp_path / "n.toml"
    none.write_text("[gate]\ndefaults = false\nssim_min = 0.5\n")
    assert main(["compare", a, b, "--gates", str(none)]) == 0
    capsys.readouterr()
    bad = tmp_path / "bad.toml"
    bad.write_text("[gate]\nflip_mx = 0.5\n")
    assert main(["compare", a, b, "--gates", str(bad)]) == 2
    assert one_error_line(capsys).startswith(
        f"tracer: error: {bad}: gate.flip_mx: unknown key; did you mean 'flip_max'?"
    )


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--gate", "sim>=0.9"], "--gate 'sim>=0.9': unknown figure 'sim'; did you mean 'ssim'? ("),
        (["--gate", "ssim=0.9"], "--gate 'ssim=0.9': expected FIGURE<=NUMBER or FIGURE>=NUMBER"),
        (["--gate", "ssim>=x"], "--gate 'ssim>=x': expected a number after >=, got 'x'"),
        (["--ssim-min", "nan"], "--ssim-min: expected a finite number, got nan"),
        (["--ppd", "0"], "--ppd: expected a positive number of pixels per degree, got 0.0"),
        (["--exposure", "-1"], "--exposure: expected a positive number, got -1.0"),
    ],
)
def test_bad_gates_and_options_are_one_line(tmp_path, capsys, args, words):
    a = npy(tmp_path / "a.npy", SMOOTH)
    assert main(["compare", a, a, *args]) == 2
    assert one_error_line(capsys).startswith(f"tracer: error: {words}")


def test_diff_writes_the_maps_through_the_manifest(tmp_path, capsys):
    a, b = npy(tmp_path / "a.npy", SMOOTH * 1.1), npy(tmp_path / "b.npy", SMOOTH)
    out = tmp_path / "diff"
    assert main(["compare", a, b, "--diff", str(out)]) == 1
    names = {"delta_e.png", "ssim.png", "flip.png", "abs_error.png", "maps.exr"}
    assert {p.name for p in out.iterdir()} == names | {MANIFEST}
    with Image.open(out / "flip.png") as im:  # the map with its colour bar beneath
        assert im.size[0] >= 32 and im.size[1] > 24
    assert main(["compare", a, b, "--diff", str(out)]) == 1  # its own folder: replaced
    (out / "mine.txt").write_text("not the tool's")
    capsys.readouterr()
    assert main(["compare", a, b, "--diff", str(out)]) == 2
    assert "holds mine.txt (not in its manifest)" in one_error_line(capsys)


def test_the_maps_exr_holds_the_per_pixel_values(tmp_path, capsys):
    import OpenEXR

    a, b = npy(tmp_path / "a.npy", SMOOTH * 1.1), npy(tmp_path / "b.npy", SMOOTH)
    main(["compare", a, b, "--diff", str(tmp_path / "d")])
    with OpenEXR.File(str(tmp_path / "d" / "maps.exr")) as f:
        channels = {k: v.pixels for k, v in f.channels().items()}
    # OpenEXR's bindings gather abs_error.R, .G, .B into one (H, W, 3) channel.
    assert set(channels) == {"delta_e", "ssim", "flip", "abs_error"}
    np.testing.assert_allclose(channels["abs_error"], SMOOTH * 0.1, rtol=1e-5)
    assert channels["flip"].shape == (24, 32) and channels["flip"].max() <= 1


def test_an_output_that_is_an_input_is_refused(tmp_path, capsys):
    a = npy(tmp_path / "a.npy", SMOOTH)
    assert main(["compare", a, a, "--json", a]) == 2
    assert "is an input of this run" in one_error_line(capsys)
    maps = tmp_path / "d" / "maps.exr"
    maps.parent.mkdir()
    write_exr(maps, {"RGB": SMOOTH})
    assert main(["compare", str(maps), a, "--diff", str(maps.parent)]) == 2
    assert "is an input of this run" in one_error_line(capsys)


def test_nan_pixels_fail_the_comparison_naming_the_file(tmp_path, capsys):
    bad = SMOOTH.copy()
    bad[3, 4, 1] = np.nan
    a, b = npy(tmp_path / "a.npy", bad), npy(tmp_path / "b.npy", SMOOTH)
    assert main(["compare", a, b]) == 1
    assert f"FAIL: {a} has 1 NaN or infinite pixels" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("name", "data", "words"),
    [
        ("a.jpg", b"\xff\xd8\xff\xe0", "expected an image file (.png, .exr"),
        ("cut.png", b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR\0\0\0\x20\0\0\0\x18\x08\x02", "cannot read"),
        ("text.pfm", b"hello", "not a PFM file"),
    ],
)
def test_unreadable_images_exit_2_in_one_line(tmp_path, capsys, name, data, words):
    path = tmp_path / name
    path.write_bytes(data)
    with guard():
        assert main(["compare", str(path), npy(tmp_path / "b.npy", SMOOTH)]) == 2
    line = one_error_line(capsys)
    assert line.startswith(f"tracer: error: {path}: ") and words in line


# ---- the pieces ----


def test_flip_is_zero_on_equal_images_and_grows_with_the_difference():
    assert flip_map(SMOOTH, SMOOTH).max() == 0
    means = [flip_map(SMOOTH * (1 + d), SMOOTH).mean() for d in (0.02, 0.1, 0.3)]
    assert 0 < means[0] < means[1] < means[2]
    bright = SMOOTH * 8  # beyond display white: LDR-FLIP sees both clipped, HDR-FLIP does not
    assert flip_map(bright * 1.2, bright).mean() < flip_map(bright * 1.2, bright, hdr=True).mean()


def test_a_later_gate_replaces_an_earlier_on_the_same_side():
    gates = combine([parse_gate("ssim>=0.5"), parse_gate("ssim<=0.9999")])
    assert [g.text() for g in gates] == [
        "ssim <= 0.9999", "ssim >= 0.5", "delta_e_mean <= 0.05", "delta_e_p99 <= 1"
    ]  # fmt: skip
    assert combine([], defaults=False) == [] and combine([]) == default_gates()
    with pytest.raises(UsageError):
        parse_gate("ssim>=inf")
