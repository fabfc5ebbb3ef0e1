"""ROI extraction: upright, handle (larger half) down, cropped; bad input."""

import numpy as np
import pytest
from conftest import instrument_mask, pad_image

from rsn.recognition.roi import NoForegroundError, extract_roi

OPTIONS = {
    "min_area_px": 100,
    "blob_fraction": 0.25,
    "group_px": 5,
    "edge_band_px": 10,
    "margin_px": 2,
}


@pytest.mark.parametrize("angle", [0, 30, 75, 120, 200, 290])
def test_roi_is_upright_with_the_heavy_end_down(angle):
    # Kind 4 has a crossbar at its handle end: the heavier half.
    mask = instrument_mask(300, 300, 4, angle_deg=angle)
    image = pad_image(300, 300, 4, angle_deg=angle)
    roi = extract_roi(image, mask, **OPTIONS)
    height, width = roi.mask.shape
    assert height > 2.5 * width
    half = height // 2
    assert np.count_nonzero(roi.mask[half:]) > 1.2 * np.count_nonzero(roi.mask[:half])
    assert roi.n_blobs == 1 and not roi.touches_border
    # A vertical shaft: the crop is as tall as the instrument's length plus the margins.
    assert abs(height - (150 + 1 + 2 * 2)) <= 3


def test_roi_does_not_depend_on_the_input_orientation():
    rois = [
        extract_roi(m, m, **OPTIONS).mask
        for m in (instrument_mask(300, 300, 1, angle_deg=a) for a in (10, 100, 190, 250))
    ]
    shapes = {r.shape for r in rois}
    assert max(s[0] for s in shapes) - min(s[0] for s in shapes) <= 3
    areas = [np.count_nonzero(r) for r in rois]
    assert max(areas) / min(areas) < 1.05


def test_no_foreground_raises():
    with pytest.raises(NoForegroundError, match="no foreground blob"):
        extract_roi(np.zeros((50, 50), np.uint8), np.zeros((50, 50), np.uint8), **OPTIONS)
    speck = np.zeros((50, 50), np.uint8)
    speck[10:15, 10:15] = 255
    with pytest.raises(NoForegroundError):
        extract_roi(speck, speck, **OPTIONS)


def test_several_blobs_keep_the_largest_and_count_them():
    mask = instrument_mask(300, 300, 0, angle_deg=0, center=(150, 80))
    mask |= instrument_mask(300, 300, 4, angle_deg=0, center=(150, 220))
    roi = extract_roi(mask, mask, **OPTIONS)
    assert roi.n_blobs == 2
    assert roi.contour[:, 1].min() > 150  # the bigger (kind 4) instrument, at y = 220


def test_touching_the_border_is_flagged_not_refused():
    mask = instrument_mask(200, 300, 0, angle_deg=0, center=(40, 100))
    roi = extract_roi(mask, mask, **OPTIONS)
    assert roi.touches_border
    assert roi.mask.shape[0] > 2 * roi.mask.shape[1]


def test_mismatched_mask_is_refused():
    with pytest.raises(ValueError, match="differ in size"):
        extract_roi(np.zeros((5, 5), np.uint8), np.zeros((6, 5), np.uint8), **OPTIONS)


def test_a_strip_along_the_border_is_dropped_but_an_instrument_reaching_it_is_kept():
    mask = instrument_mask(200, 300, 2, angle_deg=0)
    strip = mask.copy()
    strip[:, 292:] = 255  # the pad's edge along the right border, larger than the instrument
    roi = extract_roi(strip, strip, **OPTIONS)
    assert roi.n_blobs == 1 and not roi.touches_border
    assert roi.contour[:, 0].max() < 292
    reaching = instrument_mask(200, 300, 0, angle_deg=0, center=(40, 100))
    assert extract_roi(reaching, reaching, **OPTIONS).touches_border
