"""The rig's per-step float arithmetic: numpy's results to the last bit, and the mount's statics."""

import numpy as np
import pytest

from rsn.grasp.sim import vec3
from rsn.grasp.sim.geometry import axis_angle, matrix_rows, rotation_vector
from rsn.grasp.sim.mount import Mount, Spring
from rsn.grasp.sim.world import RigParams


def _vectors(seed: int, count: int = 2000) -> np.ndarray:
    # Random 3-vectors over twelve orders of magnitude, as the rig's forces and offsets span.
    rng = np.random.default_rng(seed)
    return rng.standard_normal((count, 3)) * 10.0 ** rng.integers(-8, 4, (count, 1))


def test_vec3_rounds_as_numpy_on_3_vectors():
    a, b = _vectors(0), _vectors(1)
    frames = [axis_angle(axis, 1.0) for axis in _vectors(2, 200)]
    for x, y, x_list, y_list in zip(a, b, a.tolist(), b.tolist(), strict=True):
        assert vec3.dot(x_list, y_list) == x @ y
        assert vec3.add(x_list, y_list) == tuple((x + y).tolist())
        assert vec3.sub(x_list, y_list) == tuple((x - y).tolist())
        assert vec3.scale(x_list, y_list[0]) == tuple((x * y[0]).tolist())
        assert vec3.cross(x_list, y_list) == tuple(np.cross(x, y).tolist())
    for frame, y in zip(frames, b, strict=False):
        axis = frame[:, 2]  # a strided column, as the rig's frame axis
        assert vec3.along(tuple(axis.tolist()), y.tolist()) == tuple((axis * (axis @ y)).tolist())


def test_matrix_rows_and_rotation_vector_round_as_their_numpy_forms():
    rng = np.random.default_rng(3)
    for quaternion in rng.standard_normal((500, 4)):
        x, y, z, w = quaternion / np.linalg.norm(quaternion)
        expected = [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
        assert matrix_rows(tuple(quaternion.tolist())) == np.array(expected).tolist()
    for axis, angle in zip(_vectors(4, 500), rng.uniform(0, 3, 500), strict=True):
        m = axis_angle(axis, angle)
        vee = np.array([m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]]) / 2
        sine = float(np.linalg.norm(vee))
        expected = vee * (float(np.arctan2(sine, (np.trace(m) - 1) / 2)) / sine)
        assert rotation_vector(m.tolist()) == tuple(expected.tolist())
        np.testing.assert_allclose(rotation_vector(m.tolist()), axis / np.linalg.norm(axis) * angle)


def test_an_implicit_spring_meets_a_known_load_exactly_in_statics():
    spring = Spring.of(16000.0, 0.12, time_step=1 / 240, damping_ratio=0.7)
    displacement = (1e-4, -2e-4, 3e-5)
    known = vec3.scale(displacement, spring.stiffness)
    assert spring.force(displacement, (0.0, 0.0, 0.0), known) == pytest.approx(
        vec3.scale(known, -1.0), rel=1e-12
    )
    # Against a load it does not know of, one step sees a softer spring.
    assert spring.static_stiffness < spring.stiffness


def test_the_mount_carries_the_hanging_disc_on_its_four_sensors(grasp_config):
    params = RigParams.from_config(grasp_config.grasp.rig)
    mount = Mount.from_params(params)
    weight = params.disc_mass * 9.81
    sag = weight / mount.axial.stiffness  # the disc hangs below the wrist, face down
    centre = (0.1, 0.2, 0.3 + params.disc_thickness / 2 - sag)
    disc = (centre, np.eye(3).tolist(), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    wrist = (np.array([0.1, 0.2, 0.3]), np.eye(3))
    force, torque, loads = mount.solve(wrist, disc, ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0)))
    np.testing.assert_allclose(force, (0.0, 0.0, weight), atol=1e-9)
    np.testing.assert_allclose(torque, 0.0, atol=1e-12)
    # Hanging, the springs stretch: each sensor reads a quarter of the weight off its preload.
    np.testing.assert_allclose(loads, -weight / 4, rtol=1e-9)
