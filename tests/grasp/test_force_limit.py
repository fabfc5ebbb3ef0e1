"""The arm's force limit: a press into the tray is held at wrist_max_force; free motion is not."""

from __future__ import annotations

import numpy as np
import pybullet as pb
import pytest

from rsn.grasp.sim.end_effector import EndEffector
from rsn.grasp.sim.geometry import VERTICAL
from rsn.grasp.sim.piles import Layout, build_world
from rsn.grasp.sim.world import RigParams, new_world


@pytest.fixture
def bench(rig_grasp):
    params = RigParams.from_config(rig_grasp["rig"])
    client = new_world(params)
    build_world(client, Layout([], 0, 0, False))
    start = np.array([0.0, 0.0, 0.02])
    effector = EndEffector(
        client, params, {}, np.ones(4), np.random.default_rng(0), start, VERTICAL
    )
    yield params, effector, rig_grasp["control"]
    pb.disconnect(client)


def _move(effector, goal, seconds):
    start = effector.position.copy()
    reads = int(np.ceil(seconds * effector.params.guard_hz))
    return effector.follow(lambda s: (start + s * (goal - start), VERTICAL), reads)


@pytest.mark.parametrize("speed_key", ["slow_mm_s", "approach_mm_s"])
def test_a_press_past_the_surface_is_held_at_the_arm_limit(bench, speed_key):
    params, effector, control = bench
    # Down onto the tray (z = 0) at the guarded press's or the drive's speed, to 8 mm past it:
    # far past what the limit lets the springs carry (6 N is 0.375 mm on 16 N/mm).
    speed = control[speed_key] / 1000
    goal = np.array([0.0, 0.0, -0.008])
    reads = _move(effector, goal, (0.02 - goal[2]) / speed)
    held = effector.follow(lambda s: (goal, VERTICAL), int(0.3 * params.guard_hz))
    peak = max(float(load.sum()) for _, load in reads + held)
    # The stated margin: the arm learns of the limit at the end of a read, so one read's
    # advance through the mount's axial stiffness, plus the mount's damping at that speed.
    axial = 4 * params.sensor_stiffness
    damping = 2 * params.mount_damping * np.sqrt(axial * params.disc_mass)
    margin = speed / params.guard_hz * axial + damping * speed
    assert params.wrist_max_force - 0.5 < peak <= params.wrist_max_force + margin
    final = np.mean([load.sum() for _, load in held[-12:]])
    assert final == pytest.approx(params.wrist_max_force, abs=0.1)
    assert effector.give == pytest.approx(0.008 - params.wrist_max_force / axial, abs=3e-4)


def test_free_motion_is_not_limited(bench):
    params, effector, _ = bench
    goal = np.array([0.4, 0.0, 0.15])
    _move(effector, goal, 0.3)  # a transfer: ~2 m/s at its peak
    effector.follow(lambda s: (goal, VERTICAL), 12)
    face, _ = effector.actual_face()
    assert np.linalg.norm(face - goal) < 0.001
    assert effector.give == 0.0
