"""The rig's pybullet world: its physical parameters and a headless client to simulate them in.

:func:`rig_world` is how every study, bench and calibration opens one: a DIRECT client with
gravity, the fixed time step and solver settings of ``cfg.grasp.rig``, disconnected however the
block ends.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass, field

import pybullet as pb

from rsn.grasp.sim.magnet import GRAVITY, MagnetParams


@dataclass(frozen=True)
class RigParams:
    """Physical parameters of the end effector (``cfg.grasp.rig``; SI units)."""

    time_step: float
    solver_iterations: int
    sample_hz: float
    guard_hz: float
    disc_radius: float
    disc_thickness: float
    disc_mass: float
    sensor_radius: float
    sensor_stiffness: float
    sensor_preload: float
    sensor_gain_spread: float
    sensor_noise: float
    mount_damping: float
    lateral_stiffness: float
    face_friction: float
    wrist_max_force: float
    wrist_give_speed: float
    face_rings: int
    magnet: MagnetParams = field(repr=False)

    @property
    def steps_per_read(self) -> int:
        """Physics steps between two guarded-move reads."""
        return max(1, int(round(1.0 / (self.guard_hz * self.time_step))))

    @property
    def reads_per_sample(self) -> int:
        """Guarded-move reads per logged (5 Hz) sample."""
        return max(1, int(round(self.guard_hz / self.sample_hz)))

    @property
    def tilt_stiffness(self) -> float:
        """The disc's tilt stiffness on its sensors, N m / rad."""
        return 2 * self.sensor_stiffness * self.sensor_radius**2

    @classmethod
    def from_config(cls, cfg) -> RigParams:
        """Build from the ``grasp.rig`` config node (any mapping with these keys)."""
        values = {k: float(cfg[k]) for k in cls.__dataclass_fields__ if k != "magnet"}
        values["solver_iterations"] = int(cfg["solver_iterations"])
        values["face_rings"] = int(cfg["face_rings"])
        return cls(**values, magnet=MagnetParams.from_config(cfg["magnet"]))


def new_world(params: RigParams) -> int:
    """A headless (DIRECT) pybullet client with gravity, the fixed time step and solver set."""
    client = pb.connect(pb.DIRECT)
    pb.setGravity(0, 0, -GRAVITY, physicsClientId=client)
    pb.setPhysicsEngineParameter(
        fixedTimeStep=params.time_step,
        numSolverIterations=params.solver_iterations,
        deterministicOverlappingPairs=1,
        physicsClientId=client,
    )
    return client


@contextmanager
def rig_world(rig: Mapping | RigParams) -> Iterator[tuple[int, RigParams]]:
    """A new world (:func:`new_world`) for `rig`: yields ``(client, params)``.

    Parameters
    ----------
    rig : mapping or RigParams
        The ``grasp.rig`` config node, or parameters already built from it.

    The client is disconnected when the block ends, also on an exception.
    """
    params = rig if isinstance(rig, RigParams) else RigParams.from_config(rig)
    client = new_world(params)
    try:
        yield client, params
    finally:
        pb.disconnect(client)
