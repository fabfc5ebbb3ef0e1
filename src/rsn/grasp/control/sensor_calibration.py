"""The sensors' calibration in the rig (paper, eq. 6) and the theta-to-tilt gain, on a plate.

* Minimum of each sensor: the mean reading at the ready pose (face down, in the air).
* Maximum of sensor ``x``: the face tilted by ``tilt_deg`` so that only the rim under sensor
  ``x`` touches, pressed ``press_mm`` past first touch (the paper's "only force sensor x
  makes a point contact"; the arm's force limit sets the load).
* The tilt gain ``c`` of ``tan(tilt) = c tan(theta)`` (:func:`rsn.grasp.control.forces.face_tilt`):
  the face pressed on the plate at the known tilts ``gain_tilts_deg`` (inside the linear range,
  where the disc seats flush), ``c`` the least-squares slope through the origin of
  ``tan(tilt)`` on ``tan(theta)``.
"""

from __future__ import annotations

import numpy as np
import pybullet as pb

from rsn.grasp.control import forces as fz
from rsn.grasp.control.motions import Gains, Logger, guarded_approach, hold, press, travel
from rsn.grasp.sim.end_effector import EndEffector
from rsn.grasp.sim.geometry import VERTICAL, axis_angle, frame_from_axis, quaternion
from rsn.grasp.sim.world import RigParams, rig_world
from rsn.seeding import rng

PROVISIONAL = 1.0  # tilt gain before it is fitted


def sensor_gains(seed: int, spread: float) -> np.ndarray:
    """The rig's fixed per-sensor gains ``(4,)``: ``1 + U(-spread, spread)``."""
    return 1.0 + rng(seed, "grasp", "sensor-gains").uniform(-spread, spread, 4)


def add_plate(client: int, normal: np.ndarray) -> None:
    """Add a static 100 mm steel plate through the origin with unit `normal` (3,) to `client`."""
    rotation = frame_from_axis(normal)
    plate = pb.createCollisionShape(
        pb.GEOM_BOX, halfExtents=[0.05, 0.05, 0.005], physicsClientId=client
    )
    pb.createMultiBody(
        0,
        plate,
        basePosition=(-rotation[:, 2] * 0.005).tolist(),
        baseOrientation=quaternion(rotation),
        physicsClientId=client,
    )


def probe(
    effector, calibration, gains: Gains, aim, rotation, *, standoff=0.006
) -> tuple[np.ndarray, float | None]:
    """Guarded approach to `aim`, press, hold: the normalised forces ``(4,)`` seated and the
    approach's tare (:func:`rsn.grasp.control.motions.guarded_approach`); zeros and None without
    contact."""
    log = Logger(effector, calibration, {})
    travel(effector, log, "move", aim + rotation[:, 2] * standoff, rotation, 0.1)
    hold(effector, log, "move", 0.05)
    tare = guarded_approach(
        effector, log, calibration, gains, aim, rotation, standoff=standoff, overtravel=0.006
    )
    if tare is None:
        return np.zeros(4), None
    press(effector, log, calibration, gains, tare=tare, limit=0.003)
    return fz.normalise(effector.read(hold(effector, log, "contact", 0.08)), calibration), tare


def calibrate(
    params: RigParams,
    gains_control: Gains,
    sensor_gain: np.ndarray,
    seed: int,
    *,
    tilt_deg: float,
    press_mm: float,
    gain_tilts_deg: list[float],
) -> fz.Calibration:
    """Calibrate the rig's sensors (module doc); returns min, max and the tilt gain."""
    with rig_world(params) as (client, _):
        add_plate(client, np.array([0.0, 0.0, 1.0]))
        ready = np.array([0.0, 0.0, 0.05])
        noise = rng(seed, "grasp", "calibration")
        effector = EndEffector(client, params, {}, sensor_gain, noise, ready, VERTICAL)
        effector.step(params.steps_per_read * 24)
        minimum = np.mean(
            [effector.read(effector.step(params.steps_per_read)) for _ in range(12)], axis=0
        )
        maximum = np.zeros(4)
        # Turning about these local axes lowers the rim under up, down, left, right.
        axes = ([0, 1, 0], [0, -1, 0], [-1, 0, 0], [1, 0, 0])
        rim = params.disc_radius * np.sin(np.radians(tilt_deg))
        for k, axis in enumerate(axes):
            rotation = VERTICAL @ axis_angle(np.array(axis, float), np.radians(tilt_deg))
            effector.position, effector.rotation = np.array([0.0, 0.0, rim + 0.004]), rotation
            effector.step(params.steps_per_read * 12)
            for z in np.linspace(rim + 0.004, rim - press_mm / 1000, 30):
                effector.position = np.array([0.0, 0.0, z])
                effector.step(params.steps_per_read)
            maximum[k] = np.mean(
                [effector.read(effector.step(params.steps_per_read))[k] for _ in range(12)]
            )
        provisional = fz.Calibration(minimum, maximum, PROVISIONAL)
        tangents = []
        for tilt in gain_tilts_deg:
            rotation = VERTICAL @ axis_angle(np.array([0.0, 1.0, 0.0]), np.radians(tilt))
            effector.position, effector.rotation = ready.copy(), VERTICAL
            effector.step(params.steps_per_read * 6)
            forces, _ = probe(effector, provisional, gains_control, np.zeros(3), rotation)
            theta = fz.contact_angle(fz.contact_normal(forces))
            tangents.append((np.tan(theta), np.tan(np.radians(tilt))))
        x, y = np.array(tangents).T
        tilt_gain = float((x @ y) / max(x @ x, 1e-12))
    return fz.Calibration(minimum, maximum, tilt_gain)


def calibrated_sensors(grasp, seed: int) -> tuple[np.ndarray, fz.Calibration]:
    """The rig's sensors as every study meets them: their fixed gains ``(4,)`` and calibration.

    Parameters
    ----------
    grasp : mapping
        The ``grasp`` config: ``rig`` (the gain spread), ``control`` (the guarded moves) and
        ``calibration`` (:func:`calibrate`'s keyword options).
    seed : int
        The run's seed (the gains' and the calibration's noise streams).
    """
    params = RigParams.from_config(grasp["rig"])
    gains = sensor_gains(seed, params.sensor_gain_spread)
    control = Gains.from_config(grasp["control"])
    return gains, calibrate(params, control, gains, seed, **grasp["calibration"])
