"""Background model of the empty pad, reconstructed from the border ring."""

import numpy as np
import pytest
from conftest import STEEL_BGR, instrument_mask, pad, pad_image

from rsn.recognition.background import empty_pad_frame, fit_background, foreground_mask


def test_empty_pad_frame_recovers_a_quadratic_field_exactly():
    height, width = 120, 160
    ys, xs = np.mgrid[0:height, 0:width]
    u, v = xs / (width - 1) * 2 - 1, ys / (height - 1) * 2 - 1
    field = 200 + 10 * u - 5 * v + 8 * u * u - 3 * u * v
    image = np.repeat(field[..., None], 3, axis=2).round().astype(np.uint8)
    frame, variance = empty_pad_frame(image, ring_px=4, inset_px=0)
    assert np.abs(frame.astype(int) - image.astype(int)).max() <= 1
    assert variance < 0.5


def test_empty_pad_frame_ignores_an_instrument_on_the_ring():
    image = pad(120, 160, noise=0.0)
    clean, _ = empty_pad_frame(image, ring_px=5, inset_px=2)
    image[50:60, :40] = STEEL_BGR  # an instrument reaching the left border
    frame, _ = empty_pad_frame(image, ring_px=5, inset_px=2)
    assert np.abs(frame.astype(int) - clean.astype(int)).max() <= 2


def test_foreground_mask_finds_the_instrument_and_little_else():
    image = pad_image(236, 300, 2, angle_deg=30)
    truth = instrument_mask(236, 300, 2, angle_deg=30) > 0
    model = fit_background(image, ring_px=6, inset_px=4, var_threshold=30)
    mask = foreground_mask(model, image, smooth_px=3) > 0
    iou = (mask & truth).sum() / (mask | truth).sum()
    assert iou > 0.85
    assert (mask & ~truth).sum() < 0.05 * truth.sum()


def test_an_empty_pad_has_no_foreground():
    image = pad(236, 300, seed=3)
    mask = foreground_mask(
        fit_background(image, ring_px=6, inset_px=4, var_threshold=30), image, smooth_px=7
    )
    assert mask.max() == 0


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
