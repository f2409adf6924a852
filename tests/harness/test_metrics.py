"""Metrics: invariants, the published CIEDE2000 data, and sensitivity."""

import numpy as np
import pytest

from harness.metrics import _colour, clipped_fraction, compare_images, linear_to_lab

# Pairs from Sharma, Wu and Dalal (2004), "The CIEDE2000 color-difference
# formula: implementation notes, supplementary test data" (pairs 1, 2, 7, 17, 25).
SHARMA = [
    ((50.0, 2.6772, -79.7751), (50.0, 0.0, -82.7485), 2.0425),
    ((50.0, 3.1571, -77.2803), (50.0, 0.0, -82.7485), 2.8615),
    ((50.0, 0.0, 0.0), (50.0, -1.0, 2.0), 2.3669),
    ((50.0, 2.5, 0.0), (73.0, 25.0, -18.0), 27.1492),
    ((60.2574, -34.0099, 36.2677), (60.4626, -34.1751, 39.4387), 1.2644),
]


@pytest.mark.parametrize(("lab1", "lab2", "expected"), SHARMA)
def test_ciede2000_matches_sharma_2004(lab1, lab2, expected):
    de = _colour().delta_E(np.array(lab1), np.array(lab2), method="CIE 2000")
    assert de == pytest.approx(expected, abs=1e-4)


def test_white_and_black_map_to_lab_extremes():
    lab = linear_to_lab(np.array([[[1.0, 1.0, 1.0], [0.0, 0.0, 0.0]]]))
    # colour's sRGB matrix and its tabulated D65 chromaticity differ in the 4th
    # decimal, which leaves white within 0.01 of the neutral axis.
    np.testing.assert_allclose(lab[0, 0], [100.0, 0.0, 0.0], atol=1e-2)
    np.testing.assert_allclose(lab[0, 1], [0.0, 0.0, 0.0], atol=1e-6)


def random_image(seed=0, shape=(40, 50, 3)):
    return np.random.default_rng(seed).uniform(0, 1, shape).astype(np.float32)


def test_identical_images_give_ssim_one_and_delta_e_zero():
    a = random_image()
    m = compare_images(a, a.copy()).metrics()
    assert m.ssim == pytest.approx(1.0, abs=1e-12)
    assert m.delta_e_mean == 0.0 and m.delta_e_max == 0.0


def test_brighter_image_moves_delta_e_more_than_ssim():
    a = random_image() * 0.5
    m = compare_images(a, a * 1.02).metrics()
    assert m.delta_e_mean > 0.05  # the default gate catches 2%
    assert m.ssim > 0.99


def test_masked_statistics_use_only_the_mask():
    a = random_image()
    b = a.copy()
    b[:10] = 0.0
    maps = compare_images(a, b)
    untouched = np.zeros(a.shape[:2], bool)
    untouched[20:] = True
    assert maps.metrics(untouched).delta_e_max == 0.0
    assert maps.metrics(~untouched).delta_e_mean > 1.0
    assert maps.metrics(np.zeros_like(untouched)).pixels == 0


def test_exposure_scales_both_images():
    a = random_image() * 0.1
    b = a * 1.01
    assert (
        compare_images(a, b, exposure=5.0).metrics().delta_e_mean
        > compare_images(a, b).metrics().delta_e_mean
    )


def test_clipping_fraction():
    a = np.zeros((10, 10, 3))
    a[0, :5, 1] = 2.0
    assert clipped_fraction(a) == pytest.approx(0.05)


@pytest.mark.parametrize(
    ("height", "width", "window"), [(1, 1, 1), (2, 9, 1), (3, 40, 3), (6, 6, 5), (8, 9, 7)]
)
def test_images_smaller_than_the_ssim_window_get_a_smaller_odd_one(height, width, window):
    rng = np.random.default_rng(1)
    a = rng.random((height, width, 3))
    same, darker = compare_images(a, a).metrics(), compare_images(a, a * 0.5).metrics()
    assert same.ssim == pytest.approx(1.0) and same.delta_e_max == 0
    assert darker.ssim < 0.99 and np.isfinite(darker.ssim)
    from harness.metrics import ssim_window

    assert ssim_window(height, width) == window
