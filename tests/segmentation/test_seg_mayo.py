"""Mayo mask: Otsu, the most rectangular large contour, IoU, and the empty mask."""

import cv2
import numpy as np
import pytest

from rsn.segmentation.mayo import depth_foreground, mask_iou, mayo_mask, rectangularity


def _tilted_rectangle(shape, centre, size, angle):
    mask = np.zeros(shape, np.uint8)
    box = cv2.boxPoints((centre, size, angle)).astype(np.int32)
    cv2.fillPoly(mask, [box], 255)
    return mask


def test_rectangularity_of_a_rectangle_and_a_disc():
    rectangle = _tilted_rectangle((200, 200), (100, 100), (120, 60), 30)
    disc = np.zeros((200, 200), np.uint8)
    cv2.circle(disc, (100, 100), 60, 255, -1)
    contour = lambda m: cv2.findContours(m, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)[0][0]  # noqa: E731
    assert rectangularity(contour(rectangle)) == pytest.approx(1.0, abs=0.03)
    assert rectangularity(contour(disc)) == pytest.approx(np.pi / 4, abs=0.03)


def test_the_tray_wins_over_a_rounder_blob_and_specks():
    rng = np.random.default_rng(0)
    depth = rng.integers(0, 20, (240, 320)).astype(np.uint8)
    tray = _tilted_rectangle(depth.shape, (110, 120), (150, 100), 15)
    depth[tray > 0] = 160
    blob = np.zeros(depth.shape, np.uint8)
    cv2.circle(blob, (260, 180), 45, 255, -1)
    depth[blob > 0] = 180
    depth[5:8, 300:303] = 200  # a speck: perfectly rectangular but too small
    mask = mayo_mask(depth, threshold="otsu", min_area_fraction=0.02)
    assert mask_iou(mask, tray) > 0.97
    assert mask_iou(depth_foreground(depth, threshold="otsu"), (tray | blob)) > 0.97


def test_holes_of_the_tray_are_filled():
    depth = np.zeros((100, 100), np.uint8)
    depth[10:90, 20:80] = 150
    depth[40:50, 40:50] = 0  # no depth reading on a specular instrument
    mask = mayo_mask(depth, threshold="triangle", min_area_fraction=0.05)
    assert mask[45, 45] == 255 and mask_iou(mask, depth > 0) < 1.0


def test_empty_mayo_mask_is_an_error():
    with pytest.raises(ValueError, match="empty mayo mask"):
        mayo_mask(np.zeros((50, 60), np.uint8), threshold="otsu", min_area_fraction=0.05)


def test_bad_depth_is_an_error():
    with pytest.raises(ValueError, match="uint8"):
        mayo_mask(np.zeros((50, 60, 3), np.uint8), threshold="otsu", min_area_fraction=0.05)
    with pytest.raises(ValueError, match="unknown depth threshold"):
        depth_foreground(np.zeros((5, 5), np.uint8), threshold="mean")


def test_iou():
    a = np.zeros((10, 10), bool)
    b = np.zeros((10, 10), bool)
    a[:, :5] = True
    b[:, 2:7] = True
    assert mask_iou(a, b) == pytest.approx(30 / 70)
    assert mask_iou(a, a) == 1.0


def test_mayo_masks_of_the_real_originals_match_the_authors(raw_root):
    folder = raw_root / "instrument_segmentation_dataset" / "image_original"
    ious = {"otsu": [], "triangle": []}
    for original in range(1, 61):
        depth = cv2.imread(str(folder / f"depth_{original}.jpg"), cv2.IMREAD_GRAYSCALE)
        authors = cv2.imread(str(folder / f"mask_{original}.jpg"), cv2.IMREAD_GRAYSCALE) > 127
        for threshold, values in ious.items():
            mask = mayo_mask(depth, threshold=threshold, min_area_fraction=0.05)
            values.append(mask_iou(mask, authors))
    # Otsu on the 8-bit depth JPEGs splits the tray of some frames; the triangle threshold
    # reproduces the authors' masks (their Otsu ran on the raw sensor depth).
    assert 0.83 < np.mean(ious["otsu"]) < 0.88 and min(ious["otsu"]) > 0.6
    assert np.mean(ious["triangle"]) > 0.96 and min(ious["triangle"]) > 0.95
