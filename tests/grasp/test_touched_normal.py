"""misalignment_deg is taken against the surface the face touches: on an edge, the edge's."""

from __future__ import annotations

import numpy as np
import pybullet as pb
import pytest

from rsn.grasp.calibration import VERTICAL
from rsn.grasp.geometry import angle_between, axis_angle, quaternion
from rsn.grasp.rig import EndEffector, RigParams, new_world

X = np.array([1.0, 0.0, 0.0])


@pytest.fixture
def over(rig_grasp, rig_calibration):
    """A face pointing straight down 0.2 m up, and a maker of static boxes just under it."""
    sensor_gain, _ = rig_calibration
    params = RigParams.from_config(rig_grasp["rig"])
    client = new_world(params)
    effector = EndEffector(
        client, params, {}, sensor_gain, np.random.default_rng(0), np.array([0, 0, 0.2]), VERTICAL
    )
    face, _ = effector.actual_face()

    def box(half_extents, rotation: np.ndarray, shift=(0.0, 0.0)) -> int:
        # Its highest point 2 mm under the face's centre (moved by `shift` (m) across).
        corners = np.array(np.meshgrid(*[(-h, h) for h in half_extents])).reshape(3, -1).T
        top = (corners @ rotation.T)[:, 2].max()
        shape = pb.createCollisionShape(
            pb.GEOM_BOX, halfExtents=list(half_extents), physicsClientId=client
        )
        return pb.createMultiBody(
            0,
            shape,
            basePosition=(face + np.array([*shift, -0.002 - top])).tolist(),
            baseOrientation=quaternion(rotation),
            physicsClientId=client,
        )

    yield effector, box, params.magnet.reach
    pb.disconnect(client)


def _misalignment(effector, body, reach) -> float | None:
    _, disc = effector.actual_face()
    touched = effector.face_contact().touched_normal(body, reach)
    return (
        None
        if touched is None
        else float(np.degrees(angle_between(disc[:, 2], touched, unsigned_axis=True)))
    )


def test_a_shank_on_its_edge_is_touched_on_the_edge(over):
    effector, box, reach = over
    # 80 x 20 mm broad faces 6 mm apart, turned onto a 6 mm edge: the broad face is vertical.
    on_edge = axis_angle(X, np.radians(90))
    body = box((0.04, 0.01, 0.003), on_edge)
    broad_face = on_edge[:, 2]
    _, disc = effector.actual_face()
    assert np.degrees(angle_between(disc[:, 2], broad_face, unsigned_axis=True)) == pytest.approx(
        90, abs=0.5
    )
    assert _misalignment(effector, body, reach) == pytest.approx(0.0, abs=0.5)


def test_a_tilted_plate_is_misaligned_by_its_tilt(over):
    effector, box, reach = over
    body = box((0.04, 0.03, 0.003), axis_angle(X, np.radians(20)))
    assert _misalignment(effector, body, reach) == pytest.approx(20.0, abs=0.5)


def test_a_face_over_a_neighbour_has_no_misalignment_to_the_target(over):
    effector, box, reach = over
    neighbour = box((0.04, 0.03, 0.003), np.eye(3))
    target = box((0.04, 0.03, 0.003), np.eye(3), shift=(0.0, 0.1))
    assert _misalignment(effector, neighbour, reach) == pytest.approx(0.0, abs=0.5)
    assert _misalignment(effector, target, reach) is None
