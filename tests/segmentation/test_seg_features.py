"""The 106-d patch descriptor, block by block, on patches with known answers."""

import cv2
import numpy as np
import pytest
from skimage.feature import hog

from rsn.segmentation.patch_features import (
    FEATURE_BLOCKS,
    FEATURE_DIM,
    hog_block,
    laplacian,
    patch_features,
)


def _one(color_bgr, depth_value=0, size=16):
    colors = np.zeros((1, size, size, 3), np.uint8)
    colors[:] = color_bgr
    depths = np.full((1, size, size), depth_value, np.uint8)
    return colors, depths


def test_dimension_and_blocks_cover_106():
    colors, depths = _one((10, 20, 30))
    assert patch_features(colors, depths).shape == (1, FEATURE_DIM) == (1, 106)
    widths = [block.stop - block.start for block in FEATURE_BLOCKS.values()]
    assert widths == [16, 16, 16, 36, 3, 16, 3]
    assert [b.start for b in FEATURE_BLOCKS.values()][1:] == [
        b.stop for b in FEATURE_BLOCKS.values()
    ][:-1]


def test_histograms_of_uniform_patches():
    # Pure red: gray 76, hue 0, saturation 255; depth 200 falls in bin 12.
    features = patch_features(*_one((0, 0, 255), depth_value=200))[0]
    gray = features[FEATURE_BLOCKS["gray_hist"]]
    assert gray[76 // 16] == 1.0 and gray.sum() == 1.0
    assert features[FEATURE_BLOCKS["hue_hist"]][0] == 1.0
    assert features[FEATURE_BLOCKS["sat_hist"]][15] == 1.0
    assert features[FEATURE_BLOCKS["depth_hist"]][12] == 1.0


def test_hue_histogram_separates_green_from_blue():
    green = patch_features(*_one((0, 255, 0)))[0][FEATURE_BLOCKS["hue_hist"]]
    blue = patch_features(*_one((255, 0, 0)))[0][FEATURE_BLOCKS["hue_hist"]]
    # HSV_FULL: green at 256/3 = 85, blue at 170.
    assert np.argmax(green) == 85 // 16 and np.argmax(blue) == 170 // 16


def test_half_and_half_histogram():
    colors, depths = _one((0, 0, 0))
    colors[0, :, 8:] = 255
    depths[0, 8:, :] = 255
    features = patch_features(colors, depths)[0]
    gray = features[FEATURE_BLOCKS["gray_hist"]]
    assert gray[0] == 0.5 and gray[15] == 0.5
    depth_hist = features[FEATURE_BLOCKS["depth_hist"]]
    assert depth_hist[0] == 0.5 and depth_hist[15] == 0.5


def test_global_stats_of_a_checkerboard():
    # 0/100 checkerboard: mean 50, std 50; every pixel's 4 neighbours (reflected at the border)
    # are of the other colour, so |Laplacian| = 4 * 100 everywhere.
    board = ((np.indices((16, 16)).sum(0) % 2) * 100).astype(np.uint8)
    colors = np.repeat(board[None, :, :, None], 3, axis=3)
    features = patch_features(colors, board[None])[0]
    np.testing.assert_allclose(features[FEATURE_BLOCKS["gray_stats"]], [50, 50, 400])
    np.testing.assert_allclose(features[FEATURE_BLOCKS["depth_stats"]], [50, 50, 400])


def test_stats_of_a_flat_patch_have_no_spread_or_laplacian():
    features = patch_features(*_one((90, 90, 90), depth_value=33))[0]
    np.testing.assert_allclose(features[FEATURE_BLOCKS["gray_stats"]], [90, 0, 0])
    np.testing.assert_allclose(features[FEATURE_BLOCKS["depth_stats"]], [33, 0, 0])


def test_laplacian_matches_opencv():
    patches = np.random.default_rng(1).integers(0, 256, (5, 16, 16), dtype=np.uint8)
    for patch, ours in zip(patches, laplacian(patches), strict=True):
        np.testing.assert_array_equal(
            ours, cv2.Laplacian(patch.astype(np.float64), cv2.CV_64F, ksize=1)
        )


def test_hog_matches_skimage():
    patches = np.random.default_rng(2).integers(0, 256, (20, 16, 16), dtype=np.uint8)
    reference = np.stack(
        [
            hog(
                p,
                orientations=9,
                pixels_per_cell=(8, 8),
                cells_per_block=(2, 2),
                block_norm="L2-Hys",
            )
            for p in patches
        ]
    )
    np.testing.assert_allclose(hog_block(patches), reference, atol=1e-6)


@pytest.mark.parametrize(("axis", "bin_"), [(1, 0), (0, 4)])
def test_hog_of_a_step_edge(axis, bin_):
    # A step across columns has horizontal gradients (0 degrees); across rows, 90 degrees (bin 4).
    # All four cells hold the edge equally, so L2-Hys leaves 0.5 in that bin of each cell.
    patch = np.zeros((16, 16), np.uint8)
    if axis == 1:
        patch[:, 8:] = 200
    else:
        patch[8:, :] = 200
    cells = hog_block(patch[None])[0].reshape(4, 9)
    expected = np.zeros((4, 9))
    expected[:, bin_] = 0.5
    np.testing.assert_allclose(cells, expected, atol=1e-6)
    colors = np.repeat(patch[None, :, :, None], 3, axis=3)
    np.testing.assert_allclose(
        patch_features(colors, patch[None])[0][FEATURE_BLOCKS["hog"]], expected.ravel(), atol=1e-6
    )


def test_bad_patches_are_refused():
    colors, depths = _one((1, 2, 3))
    with pytest.raises(ValueError, match="depth patches"):
        patch_features(colors, depths[:, :8, :8])
    with pytest.raises(ValueError, match="colour patches"):
        patch_features(colors[..., 0], depths)
    small_colors, small_depths = _one((1, 2, 3), size=8)
    with pytest.raises(ValueError, match="16x16"):
        patch_features(small_colors, small_depths)
