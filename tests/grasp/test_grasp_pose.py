import numpy as np
import pytest

from rsn.grasp.perception.pose import estimate_pose


def _bars(angle_deg: float, shape=(200, 240)) -> np.ndarray:
    # Three parallel bars (instruments seen from above) along `angle_deg`, touching side by side.
    rows, cols = np.mgrid[: shape[0], : shape[1]]
    theta = np.radians(angle_deg)
    along = (cols - 120) * np.cos(theta) + (rows - 100) * np.sin(theta)
    across = -(cols - 120) * np.sin(theta) + (rows - 100) * np.cos(theta)
    mask = (np.abs(along) < 70) & (np.abs(across) < 24)
    stripes = ((across + 24) // 16).astype(int)
    depth = np.where(mask, 150 + 20 * (stripes % 2), 100).astype(np.uint8)
    return mask, depth


@pytest.mark.parametrize("angle", [0.0, 30.0, -60.0])
def test_dominant_direction_and_grasp_point_of_parallel_bars(angle):
    mask, depth = _bars(angle)
    pose = estimate_pose(mask, depth)
    assert pose.from_hough
    direction = np.array([np.cos(np.radians(angle)), np.sin(np.radians(angle))])
    assert abs(pose.direction @ direction) > np.cos(np.radians(3))
    # The grasp point is where the perpendicular through the centroid leaves the pile,
    # ~24 px from the centroid, on the image-bottom side.
    np.testing.assert_allclose(pose.centroid, [120, 100], atol=1.0)
    assert np.linalg.norm(pose.grasp_point - pose.centroid) == pytest.approx(24, abs=1.5)
    assert pose.grasp_point[1] >= pose.far_point[1]
    assert abs((pose.grasp_point - pose.centroid) @ pose.direction) < 1.0


def test_sigma_h_of_a_flat_and_a_ridged_pile():
    mask, depth = _bars(0.0)
    flat = estimate_pose(mask, np.where(mask, 160, 0).astype(np.uint8), image=depth)
    assert flat.sigma_h == pytest.approx(0.0, abs=1e-12)
    ridged = estimate_pose(mask, depth)
    # Stripes of 150 and 170: the profile alternates, std ~ 10/255.
    assert ridged.sigma_h == pytest.approx(10 / 255, rel=0.15)
    assert ridged.standing(0.02) and not flat.standing(0.02)


def test_zero_depth_is_left_out_of_the_profile():
    mask, depth = _bars(0.0)
    holed = np.where(mask, 160, 0).astype(np.uint8)
    holed[100:106, :] = 0
    pose = estimate_pose(mask, holed, image=depth)
    assert pose.sigma_h == pytest.approx(0.0, abs=1e-12)
    assert len(pose.profile) < np.count_nonzero(mask[:, 120]) * 2


def test_empty_mask_and_size_mismatch_are_errors():
    with pytest.raises(ValueError, match="frame 7: the pile mask is empty"):
        estimate_pose(np.zeros((20, 20), bool), np.zeros((20, 20), np.uint8), name="frame 7")
    with pytest.raises(ValueError, match="differ in size"):
        estimate_pose(np.ones((20, 20), bool), np.zeros((20, 21), np.uint8))


def test_real_piles_of_original_1(real_frame):
    piles = real_frame["pile"]
    for k in np.unique(piles[piles > 0]):
        mask = piles == k
        pose = estimate_pose(mask, real_frame["depth"], image=real_frame["color"], name=f"pile {k}")
        for point in (pose.grasp_point, pose.far_point):
            col, row = np.round(point).astype(int)
            assert mask[row, col], f"pile {k}: chord end {point} outside the pile"
        assert pose.grasp_point[1] >= pose.far_point[1]
        assert 0 < pose.sigma_h < 0.5
        assert len(pose.lines) > 0
