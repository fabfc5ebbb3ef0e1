"""The guarded approach calls contact on a touch, not on the disc's weight off the ready pose."""

from __future__ import annotations

import numpy as np
import pybullet as pb
import pytest

from rsn.grasp.control import forces as fz
from rsn.grasp.control.motions import Gains, Logger, guarded_approach, hold, press, travel
from rsn.grasp.sim.end_effector import EndEffector
from rsn.grasp.sim.geometry import VERTICAL, axis_angle
from rsn.grasp.sim.piles import Layout, build_world
from rsn.grasp.sim.world import RigParams, new_world

OBLIQUE = VERTICAL @ axis_angle(np.array([1.0, 0.0, 0.0]), np.radians(50))


@pytest.fixture
def oblique(rig_grasp, rig_calibration):
    """The end effector 50 degrees off the ready pose over the bare tray (top at z = 0)."""
    sensor_gain, calibration = rig_calibration
    params = RigParams.from_config(rig_grasp["rig"])
    client = new_world(params)
    build_world(client, Layout([], 0, 0, False))
    effector = EndEffector(
        client, params, {}, sensor_gain, np.random.default_rng(0), np.array([0, 0, 0.2]), VERTICAL
    )
    log = Logger(effector, calibration, {})
    yield effector, log, calibration, Gains.from_config(rig_grasp["control"])
    pb.disconnect(client)


def _at_rest(effector, log, calibration, aim, standoff) -> float:
    travel(effector, log, "move", aim + OBLIQUE[:, 2] * standoff, OBLIQUE, 0.5)
    return float(fz.normalise(effector.read(hold(effector, log, "move", 0.2)), calibration).sum())


def test_an_oblique_approach_through_free_air_finds_no_contact(oblique):
    effector, log, calibration, gains = oblique
    aim = np.array([0.0, 0.0, 0.1])  # 100 mm above the tray: nothing within reach
    # Tilted, the disc's weight loads the sensors past the contact threshold without a touch:
    # an absolute threshold would stop here.
    assert _at_rest(effector, log, calibration, aim, 0.02) > gains.contact_threshold
    tare = guarded_approach(
        effector, log, calibration, gains, aim, OBLIQUE, standoff=0.02, overtravel=0.01
    )
    assert tare is None


def test_an_oblique_approach_onto_the_tray_touches_and_presses(oblique):
    effector, log, calibration, gains = oblique
    aim = np.zeros(3)
    resting = _at_rest(effector, log, calibration, aim, 0.02)
    tare = guarded_approach(
        effector, log, calibration, gains, aim, OBLIQUE, standoff=0.02, overtravel=0.012
    )
    assert tare == pytest.approx(resting, abs=0.02)
    press(effector, log, calibration, gains, tare=tare, limit=0.004)
    pressed = float(
        fz.normalise(effector.read(hold(effector, log, "contact", 0.05)), calibration).sum()
    )
    assert pressed - tare >= gains.press_threshold * 0.8
    face, _ = effector.actual_face()
    assert face[2] < 0.012  # the rim is on the tray: the face centre a disc radius's lift above
