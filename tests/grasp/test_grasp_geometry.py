"""Frames and rotations: the relative rotation is exact, and a commanded move ends where told."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from rsn.grasp.control.motions import Logger, hold, travel
from rsn.grasp.control.sensor_calibration import add_plate
from rsn.grasp.sim.end_effector import EndEffector
from rsn.grasp.sim.geometry import (
    VERTICAL,
    angle_between,
    axis_angle,
    frame_from_axis,
    matrix,
    quaternion,
    relative_rotation,
    rotation_vector,
    slerp,
)
from rsn.grasp.sim.world import RigParams, rig_world

FRAMES = Rotation.random(12, random_state=3).as_matrix()


@pytest.mark.parametrize("k", range(6))
def test_relative_rotation_composes_exactly_and_its_reverse_does_not(k):
    start, end = FRAMES[2 * k], FRAMES[2 * k + 1]
    axis, angle = relative_rotation(start, end)
    np.testing.assert_allclose(start @ axis_angle(axis, angle), end, atol=1e-9)
    # Composing on the other side (a world-frame axis used as a body one) misses the target.
    assert not np.allclose(axis_angle(axis, angle) @ start, end, atol=1e-3)
    np.testing.assert_allclose(slerp(start, end)(1.0), end, atol=1e-9)
    np.testing.assert_allclose(slerp(start, end)(0.0), start, atol=1e-12)


def test_half_turns_quaternions_and_rotation_vectors():
    half = axis_angle(np.array([0.0, 1.0, 1.0]), np.pi)
    axis, angle = relative_rotation(np.eye(3), half)
    assert angle == pytest.approx(np.pi)
    np.testing.assert_allclose(axis_angle(axis, angle), half, atol=1e-9)
    for frame in FRAMES:
        np.testing.assert_allclose(matrix(quaternion(frame)), frame, atol=1e-9)
    small = axis_angle(np.array([1.0, 2.0, -1.0]), 0.3)
    expected = np.array([1, 2, -1]) / np.sqrt(6) * 0.3
    np.testing.assert_allclose(rotation_vector(small.tolist()), expected)
    frame = frame_from_axis(np.array([0.0, 1.0, 1.0]))
    np.testing.assert_allclose(frame @ frame.T, np.eye(3), atol=1e-12)
    assert angle_between(frame[:, 2], np.array([0.0, 0.0, -1.0]), unsigned_axis=True) == (
        pytest.approx(np.pi / 4)
    )


def test_a_commanded_move_ends_at_the_commanded_pose(rig_grasp, rig_calibration):
    # The end effector, in the air, travels to a tilted and turned pose: the disc's face ends
    # there (within the sag of its springs under its weight).
    params = RigParams.from_config(rig_grasp["rig"])
    gains, calibration = rig_calibration
    with rig_world(params) as (client, _):
        add_plate(client, np.array([0.0, 0.0, 1.0]))
        start = np.array([0.0, 0.0, 0.1])
        effector = EndEffector(client, params, {}, gains, np.random.default_rng(0), start, VERTICAL)
        goal = VERTICAL @ axis_angle(np.array([1.0, 1.0, 0.0]), np.radians(25))
        goal = goal @ axis_angle(np.array([0.0, 0.0, 1.0]), np.radians(70))
        position = np.array([0.05, -0.03, 0.12])
        log = Logger(effector, calibration, {})
        travel(effector, log, "move", position, goal, 0.5)
        hold(effector, log, "move", 0.3)
        face, frame = effector.actual_face()
        assert np.linalg.norm(face - position) < 0.5e-3
        assert np.degrees(relative_rotation(frame, goal)[1]) < 0.3
        assert [row["phase"] for row in log.rows] == ["move"] * len(log.rows)
        assert np.all(np.diff([row["time_s"] for row in log.rows]) > 0)
