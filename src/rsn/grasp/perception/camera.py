"""The rig's depth camera and the optical approach (paper, "Pose Estimation").

The camera is a top view by ray casting (:func:`heightmap`), formed into an 8-bit image like
the dataset's depth images by :mod:`rsn.grasp.perception.depth_model` (:func:`camera_view`). The
approach (:func:`plan_approach`) is what OLG executes and RG starts from:

* the pile's pose from :func:`rsn.grasp.perception.pose.estimate_pose` on that image (the
ground-truth
  pile mask plays the segmentation); ``sigma_h > sigma_ref`` calls it standing;
* the grasp point: walking the scan line in from the pile's contour, the front instrument is
  the first run of pixels within ``step_mm`` of each other's height; the aim is its middle
  (at most ``max_inset_mm`` in), so that the disc sits across the shank, not on its edge;
* the approach axis: a flat pile's top surface normal from a least-squares plane through the
  depth pixels within ``patch_mm`` of the aim and within ``step_mm`` of its height; a standing
  pile's from the slope of the depth profile at the grasp end (``slope_window_mm``).

Its error against the target's true face normal is measured per trial, not assumed. On top,
``noise``: the hand-eye calibration's residual, ``position_mm`` per axis and ``angle_deg`` per
tilt axis (1 sigma), the size eye-to-hand calibrations of a Kinect v1 on an arm report (a few
mm, about a degree); and, for the sensitivity study, an added error of exactly
``added_angle_deg`` in a random direction.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pybullet as pb

from rsn.grasp.perception.depth_model import depth_image
from rsn.grasp.perception.pose import PoseEstimate, estimate_pose
from rsn.grasp.sim.end_effector import SCENE_GROUPS
from rsn.grasp.sim.geometry import axis_angle, frame_from_axis


@dataclass(frozen=True)
class Approach:
    """The optical plan: aim point ``(3,)`` (m), wrist frame ``(3, 3)``, the pose and its call."""

    aim: np.ndarray
    rotation: np.ndarray
    pose: PoseEstimate
    standing: bool
    estimated_normal: np.ndarray


def heightmap(
    client: int,
    bodies: list[int],
    *,
    centre: tuple[float, float],
    size: tuple[float, float],
    resolution: float,
    within: tuple[float, float, float, float] | None = None,
) -> tuple[np.ndarray, np.ndarray, dict]:
    """A top-down height image of the scene by ray casting (the rig's depth camera).

    Parameters
    ----------
    client : int
    bodies : list of int
        The instruments; the returned label image says which one each pixel sees.
    centre : (float, float), keyword-only
        World ``(x, y)`` of the image centre, metres.
    size : (float, float), keyword-only
        ``(width along x, height along y)`` in metres.
    resolution : float, keyword-only
        Metres per pixel.
    within : (x_min, y_min, x_max, y_max) or None, keyword-only
        Cast rays only at the pixels in this world box (m); the others see the bare tray
        (height 0, label -1). None casts every pixel.

    Returns
    -------
    height : (H, W) float64
        Height above the tray in metres (0 where the ray meets the tray).
    label : (H, W) int64
        Index into `bodies` of the instrument seen, -1 for none.
    geometry : dict
        ``{"x0", "y0", "resolution"}``: pixel ``(r, c)`` is world
        ``(x0 + c * resolution, y0 - r * resolution)`` (row 0 is the back of the tray, so the
        robot is at the image's bottom, as in the dataset's camera view).
    """
    cols, rows = int(round(size[0] / resolution)), int(round(size[1] / resolution))
    x0 = centre[0] - size[0] / 2 + resolution / 2
    y0 = centre[1] + size[1] / 2 - resolution / 2
    xs = x0 + np.arange(cols) * resolution
    ys = y0 - np.arange(rows) * resolution
    grid_x, grid_y = np.meshgrid(xs, ys)
    cast = np.ones(grid_x.size, dtype=bool)
    if within is not None:
        x_min, y_min, x_max, y_max = within
        cast = (
            (grid_x >= x_min) & (grid_x <= x_max) & (grid_y >= y_min) & (grid_y <= y_max)
        ).ravel()
    top, bottom = 0.2, -0.02
    starts = np.column_stack([grid_x.ravel(), grid_y.ravel(), np.full(grid_x.size, top)])[cast]
    ends = starts.copy()
    ends[:, 2] = bottom
    hit_body = np.full(len(starts), -1, dtype=np.int64)
    hit_z = np.zeros(len(starts))
    chunk = 16384  # pybullet caps a batch's size
    for begin in range(0, len(starts), chunk):
        hits = pb.rayTestBatch(
            starts[begin : begin + chunk].tolist(),
            ends[begin : begin + chunk].tolist(),
            collisionFilterMask=SCENE_GROUPS,
            physicsClientId=client,
        )
        hit_body[begin : begin + len(hits)] = [hit[0] for hit in hits]
        hit_z[begin : begin + len(hits)] = [hit[3][2] for hit in hits]
    index = np.full(max([*bodies, int(hit_body.max(initial=-1))]) + 2, -1, dtype=np.int64)
    index[np.asarray(bodies, dtype=np.int64)] = np.arange(len(bodies))
    seen = hit_body >= 0
    height = np.zeros(grid_x.size)
    label = np.full(grid_x.size, -1, dtype=np.int64)
    height[np.flatnonzero(cast)[seen]] = np.maximum(0.0, hit_z[seen])
    label[np.flatnonzero(cast)[seen]] = index[hit_body[seen]]
    geometry = {"x0": float(x0), "y0": float(y0), "resolution": float(resolution)}
    return height.reshape(rows, cols), label.reshape(rows, cols), geometry


def camera_view(
    client: int,
    bodies: list[int],
    members: list[int],
    camera: dict,
    noise_rng: np.random.Generator,
    *,
    margin: float | None = None,
) -> tuple[np.ndarray, np.ndarray, dict[str, float]]:
    """The depth camera's view of the pile `members` (indices into `bodies`).

    With `margin` (m), rays are cast only within the pile's bounding box grown by `margin`
    (elsewhere the image shows the bare tray), for a fraction of the rays: the pose estimate
    and the approach read the pile's pixels and a few around them, so they see the same image
    there as long as `margin` exceeds the camera's reach across pixels (the kinect model's
    blur and its 8 x 8 JPEG blocks: a few pixels); only a grazing ray that Bullet's batch
    resolves differently moves it (microns at the aim, a pixel of the mask, on the tray test).

    Returns
    -------
    depth : (H, W) uint8
        The image of ``camera["model"]`` (:func:`rsn.grasp.perception.depth_model.depth_image`).
    mask : (H, W) bool
        The pile (ground truth, standing in for the segmentation).
    geometry : dict
        Pixel-to-world mapping (:func:`heightmap`).
    """
    xy = np.array(
        [
            pb.getBasePositionAndOrientation(bodies[i], physicsClientId=client)[0][:2]
            for i in members
        ]
    )
    within = None
    if margin is not None:
        boxes = np.array([pb.getAABB(bodies[i], physicsClientId=client) for i in members])
        low, high = boxes[:, 0, :2].min(axis=0) - margin, boxes[:, 1, :2].max(axis=0) + margin
        within = (low[0], low[1], high[0], high[1])
    height, label, geometry = heightmap(
        client,
        bodies,
        centre=tuple(xy.mean(axis=0)),
        size=tuple(camera["roi"]),
        resolution=camera["resolution"],
        within=within,
    )
    depth = depth_image(height, label, camera, noise_rng)
    return depth, np.isin(label, members), geometry


def plan_approach(
    depth,
    mask,
    geometry,
    grasp: dict[str, Any],
    sigma_ref: float,
    noise_rng,
    *,
    added_angle_deg,
    name,
) -> Approach:
    """The approach from the depth image (module doc), with the hand-eye and added errors."""
    camera, pose_cfg, noise = grasp["camera"], grasp["pose"], grasp["noise"]
    pose = estimate_pose(mask, depth, name=name, **pose_cfg["hough"])
    standing = pose.standing(sigma_ref)
    resolution = geometry["resolution"]
    heights = (depth.astype(float) - camera["depth_offset"]) / camera["depth_levels_per_mm"] / 1000

    def world(point):
        return np.array(
            [geometry["x0"] + point[0] * resolution, geometry["y0"] - point[1] * resolution]
        )

    target_px = _front_middle(pose, heights, pose_cfg, resolution)
    col, row = np.round(target_px).astype(int)
    aim = np.array([*world(target_px), max(0.0, heights[row, col])])
    outward = world(pose.grasp_point) - world(pose.far_point)
    outward = np.array([*outward / max(np.linalg.norm(outward), 1e-9), 0.0])
    if standing:
        tilt = _tilt_from_profile(pose, camera, resolution, pose_cfg)
        normal = np.cos(tilt) * np.array([0.0, 0.0, 1.0]) + np.sin(tilt) * outward
    else:
        normal = _patch_normal(heights, mask, (col, row), aim[2], pose_cfg, resolution)
    dominant = np.array([*pose.direction * [1, -1], 0.0])
    rotation = frame_from_axis(normal, roll_reference=dominant)
    aim = aim + noise_rng.normal(0.0, noise["position_mm"] / 1000, 3)
    jitter = np.radians(noise["angle_deg"]) * noise_rng.normal(size=2)
    rotation = rotation @ axis_angle(np.array([1.0, 0.0, 0.0]), jitter[0])
    rotation = rotation @ axis_angle(np.array([0.0, 1.0, 0.0]), jitter[1])
    direction = noise_rng.uniform(0.0, 2 * np.pi)
    added = np.array([np.cos(direction), np.sin(direction), 0.0])
    rotation = rotation @ axis_angle(added, np.radians(added_angle_deg))
    return Approach(aim, rotation, pose, standing, normal)


def _front_middle(pose: PoseEstimate, heights, pose_cfg, resolution) -> np.ndarray:
    # Chord samples are 0.5 px apart; the front instrument's run of similar heights.
    pixels = np.round(pose.chord).astype(int)
    along = heights[pixels[:, 1], pixels[:, 0]]
    step = pose_cfg["step_mm"] / 1000
    start = min(2, len(along) - 1)
    end = start
    while end + 1 < len(along) and abs(along[end + 1] - along[start]) <= step:
        end += 1
    limit = int(round(pose_cfg["max_inset_mm"] / 1000 / resolution * 2))
    return pose.chord[min((start + end) // 2, limit, len(pose.chord) - 1)]


def _patch_normal(heights, mask, centre, height, pose_cfg, resolution) -> np.ndarray:
    rows, cols = np.indices(heights.shape)
    radius = pose_cfg["patch_mm"] / 1000 / resolution
    near = ((cols - centre[0]) ** 2 + (rows - centre[1]) ** 2 <= radius**2) & mask
    near &= np.abs(heights - height) <= pose_cfg["step_mm"] / 1000
    if near.sum() < 6:
        return np.array([0.0, 0.0, 1.0])
    x = cols[near] * resolution
    y = -rows[near] * resolution
    design = np.column_stack([x, y, np.ones(near.sum())])
    (a, b, _), *_ = np.linalg.lstsq(design, heights[near], rcond=None)
    normal = np.array([-a, -b, 1.0])
    return normal / np.linalg.norm(normal)


def _tilt_from_profile(pose, camera, resolution, pose_cfg) -> float:
    # Slope of the height (mm) against distance (mm) over the profile's first window.
    distance = pose.profile_offset * resolution * 1000
    heights = (pose.profile * 255 - camera["depth_offset"]) / camera["depth_levels_per_mm"]
    window = distance <= pose_cfg["slope_window_mm"]
    if window.sum() < 3:
        return np.radians(pose_cfg["max_tilt_deg"])
    slope = np.polyfit(distance[window], heights[window], 1)[0]
    return float(np.clip(np.arctan(max(slope, 0.0)), 0.0, np.radians(pose_cfg["max_tilt_deg"])))
