"""The arm's force limit: a press into the tray is held at wrist_max_force; free motion is not."""

from __future__ import annotations

import numpy as np
import pybullet as pb
import pytest

from rsn.grasp.calibration import VERTICAL
from rsn.grasp.rig import EndEffector, RigParams, new_world
from rsn.grasp.scene import Layout, build_world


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


def test_a_press_past_the_surface_is_held_at_the_arm_limit(bench):
    params, effector, control = bench
    # OLG's approach: at approach_mm_s to press_mm past the surface (the tray, z = 0), then 5 mm
    # further, far past what the limit allows the springs to carry.
    speed = control["approach_mm_s"] / 1000
    goal = np.array([0.0, 0.0, -(control["press_mm"] + 5) / 1000])
    reads = _move(effector, goal, (0.02 - goal[2]) / speed)
    held = effector.follow(lambda s: (goal, VERTICAL), int(0.3 * params.guard_hz))
    peak = max(float(load.sum()) for _, load in reads + held)
    # The stated margin: one guard read's advance at the approach speed through the mount's
    # axial stiffness (the arm reacts within the read) and 1 N for the disc's impact.
    margin = speed / params.guard_hz * 4 * params.sensor_stiffness + 1.0
    assert peak <= params.wrist_max_force + margin
    assert peak > params.wrist_max_force - 0.5  # it did press up to the limit
    final = np.mean([load.sum() for _, load in held[-12:]])
    assert params.wrist_max_force - 1.5 <= final <= params.wrist_max_force + 0.5
    assert effector.give > 0.004  # the arm gave way by most of the 8 mm asked past the surface


def test_free_motion_is_not_limited(bench):
    params, effector, _ = bench
    goal = np.array([0.4, 0.0, 0.15])
    _move(effector, goal, 0.3)  # a transfer: ~2 m/s at its peak
    effector.follow(lambda s: (goal, VERTICAL), 12)
    face, _ = effector.actual_face()
    assert np.linalg.norm(face - goal) < 0.001
    assert effector.give == 0.0
