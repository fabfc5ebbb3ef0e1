"""Background model of the empty pad: the border ring, the padding-aware whole-image fit."""

import cv2
import numpy as np
import pytest
from conftest import STEEL_BGR, background_settings, instrument_mask, pad, pad_image

from rsn.recognition.background import fit_pad, fit_pad_foreground, foreground_mask
from rsn.recognition.pad_fit import content_box, empty_pad_frame, robust_pad_frame
from rsn.recognition.perturb import perturb
from rsn.recognition.settings import BackgroundSettings

RING = background_settings("ring", var_threshold=30)
ROBUST = BackgroundSettings(**{**RING.__dict__, "method": "robust"})


def _field_image(height=120, width=160):
    ys, xs = np.mgrid[0:height, 0:width]
    u, v = xs / (width - 1) * 2 - 1, ys / (height - 1) * 2 - 1
    field = 200 + 10 * u - 5 * v + 8 * u * u - 3 * u * v
    return np.repeat(field[..., None], 3, axis=2).round().astype(np.uint8)


def test_both_fits_recover_a_quadratic_field_exactly():
    image = _field_image()
    for frame, variance in (
        empty_pad_frame(image, ring_px=4, inset_px=0),
        robust_pad_frame(image, step_px=3, outlier_sigmas=3.0, iterations=2),
    ):
        assert np.abs(frame.astype(int) - image.astype(int)).max() <= 1
        assert variance < 0.5


def test_the_fits_ignore_the_instrument():
    image = pad(120, 160, noise=0.0)
    clean, _ = empty_pad_frame(image, ring_px=5, inset_px=2)
    image[50:60, :40] = STEEL_BGR  # an instrument reaching the left border
    frame, _ = empty_pad_frame(image, ring_px=5, inset_px=2)
    assert np.abs(frame.astype(int) - clean.astype(int)).max() <= 2
    image[20:100, 70:90] = STEEL_BGR  # and one across the middle, where no ring looks
    frame, _ = robust_pad_frame(image, step_px=2, outlier_sigmas=3.0, iterations=2)
    assert np.abs(frame.astype(int) - clean.astype(int)).max() <= 2


@pytest.mark.parametrize("settings", [RING, ROBUST], ids=["ring", "robust"])
def test_foreground_mask_finds_the_instrument_and_little_else(settings):
    image = pad_image(236, 300, 2, angle_deg=30)
    truth = instrument_mask(236, 300, 2, angle_deg=30) > 0
    mask = foreground_mask(fit_pad(image, settings), image, smooth_px=3) > 0
    iou = (mask & truth).sum() / (mask | truth).sum()
    assert iou > 0.85
    assert (mask & ~truth).sum() < 0.05 * truth.sum()


@pytest.mark.parametrize("settings", [RING, ROBUST], ids=["ring", "robust"])
def test_an_empty_pad_has_no_foreground(settings):
    image = pad(236, 300, seed=3)
    assert foreground_mask(fit_pad(image, settings), image, smooth_px=7).max() == 0


@pytest.mark.parametrize("kind", ["pad_replicate", "pad_flat"])
@pytest.mark.parametrize("px", [10, 20, 40])
def test_padding_is_cut_off_and_the_instrument_found_as_without_it(kind, px):
    # The instrument reaches the bottom border: replicating the border draws it out into the
    # padding, which must not become part of the instrument.
    center = (150, 200)
    image = pad_image(236, 300, 3, angle_deg=80, center=center)
    truth = instrument_mask(236, 300, 3, angle_deg=80, center=center) > 0
    padded = perturb(image, kind, px, seed=0)
    assert content_box(padded) == (px, px + 236, px, px + 300)
    model = fit_pad(padded, ROBUST)
    mask = foreground_mask(model, padded, smooth_px=3) > 0
    assert mask.shape == truth.shape
    iou = (mask & truth).sum() / (mask | truth).sum()
    assert iou > 0.85, iou
    clean = foreground_mask(fit_pad(image, ROBUST), image, smooth_px=3)
    np.testing.assert_array_equal(mask, clean > 0)


def test_the_robust_model_keeps_a_faint_instrument_under_sensor_noise():
    image = pad(236, 300, seed=1, noise=0.0)
    truth = instrument_mask(236, 300, 2, angle_deg=20) > 0
    image[truth] = np.clip(image[truth].astype(int) - 35, 0, 255)  # faint steel
    noisy = perturb(image, "noise", 8, seed=2)
    found = {}
    for settings in (RING, ROBUST):
        mask = foreground_mask(fit_pad(noisy, settings), noisy, smooth_px=3) > 0
        found[settings.method] = (mask & truth).sum() / truth.sum()
    assert found["robust"] > 0.8, found


def test_content_box_keeps_a_real_image_whole():
    image = pad(120, 160, seed=5)
    assert content_box(image) == (0, 120, 0, 160)
    rotated = cv2.warpAffine(
        image, cv2.getRotationMatrix2D((80, 60), 45, 1.0), (160, 120), borderValue=(0, 0, 0)
    )
    assert content_box(rotated) == (0, 120, 0, 160)  # corners filled, no whole line flat


@pytest.mark.parametrize(
    ("image", "ring"),
    [
        (np.zeros((50, 60), np.uint8), 3),
        (np.zeros((50, 60, 3), np.float32), 3),
        (np.zeros((10, 60, 3), np.uint8), 5),
    ],
)
def test_bad_input_is_refused(image, ring):
    with pytest.raises(ValueError):
        empty_pad_frame(image, ring_px=ring, inset_px=1)
    if image.ndim != 3 or image.dtype != np.uint8:
        with pytest.raises(ValueError, match="uint8"):
            fit_pad(image, ROBUST)


@pytest.mark.parametrize("settings", [RING, ROBUST], ids=["ring", "robust"])
def test_fit_pad_foreground_is_the_model_and_mask_of_the_two_calls(settings):
    image = perturb(pad_image(236, 300, 3, angle_deg=20), "pad_flat", 12, seed=0)
    image = perturb(image, "noise", 8, seed=1)
    model, mask = fit_pad_foreground(image, settings)
    alone = fit_pad(image, settings)
    assert model.box == alone.box and model.variance == alone.variance
    assert np.array_equal(model.frame, alone.frame)
    assert np.array_equal(mask, foreground_mask(alone, image, smooth_px=settings.smooth_px))
