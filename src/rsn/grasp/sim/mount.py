"""The sensor mount between wrist and disc: implicit spring-dampers, solved in Python floats.

The sensors' springs and the mount's guide act per degree of freedom (axial, tilt, lateral,
twist) as implicit spring-dampers (backward Euler on the spring: a 0.1 kg disc on 16 kN/m
springs would ring at 1/240 s steps otherwise). :mod:`rsn.grasp.sim.end_effector` describes the rig.

It runs every physics step, so it works in Python floats (:mod:`rsn.grasp.sim.vec3`, bit for
bit the numpy form's results); its three matrix products stay in numpy.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rsn.grasp.sim.geometry import rotation_vector
from rsn.grasp.sim.magnet import GRAVITY
from rsn.grasp.sim.vec3 import Vector, add, along, dot, scale, sub


@dataclass(frozen=True)
class Spring:
    """One degree of freedom's implicit spring-damper over a fixed time step.

    ``damping`` is the damper's coefficient ``2 zeta sqrt(k m)``; ``divisor`` the
    backward-Euler step's ``1 + dt (k dt + c) / m`` (both constants of the spring).
    """

    stiffness: float
    inertia: float
    time_step: float
    damping: float
    divisor: float

    @classmethod
    def of(cls, stiffness: float, inertia: float, *, time_step: float, damping_ratio: float):
        """The spring of `stiffness` on `inertia` (SI) at `time_step` s and `damping_ratio`."""
        damping = 2 * damping_ratio * math.sqrt(stiffness * inertia)
        divisor = 1 + time_step * (stiffness * time_step + damping) / inertia
        return cls(stiffness, inertia, time_step, damping, divisor)

    @property
    def static_stiffness(self) -> float:
        """Its static stiffness against a load the step does not know of (a contact): the
        backward-Euler division softens it."""
        return self.stiffness / self.divisor

    def force(self, displacement: Vector, velocity: Vector, known: Vector) -> Vector:
        """Force (or torque) ``(3,)`` over the next step, from the velocity it leaves.

        Backward Euler with the step's `known` load: stable at any stiffness, exact in
        statics under known loads.
        """
        dt, k, m, divisor = self.time_step, self.stiffness, self.inertia, self.divisor
        (x0, x1, x2), (v0, v1, v2), (q0, q1, q2) = displacement, velocity, known
        return (
            m * ((v0 + dt * (q0 - k * x0) / m) / divisor - v0) / dt - q0,
            m * ((v1 + dt * (q1 - k * x1) / m) / divisor - v1) / dt - q1,
            m * ((v2 + dt * (q2 - k * x2) / m) / divisor - v2) / dt - q2,
        )


@dataclass(frozen=True)
class Mount:
    """The disc's four springs (:meth:`from_params`); the arm's force limit is the wrist's
    (:class:`rsn.grasp.sim.end_effector.EndEffector`)."""

    axial: Spring
    lateral: Spring
    tilt: Spring
    twist: Spring
    half_thickness: float
    weight: float
    sensor_radius: float

    @classmethod
    def from_params(cls, params) -> Mount:
        """From :class:`rsn.grasp.sim.end_effector.RigParams`."""
        p, mass = params, params.disc_mass
        options = {"time_step": p.time_step, "damping_ratio": p.mount_damping}
        axial = Spring.of(4 * p.sensor_stiffness, mass, **options)
        return cls(
            axial=axial,
            lateral=Spring.of(p.lateral_stiffness, mass, **options),
            tilt=Spring.of(
                p.tilt_stiffness,
                mass * (3 * p.disc_radius**2 + p.disc_thickness**2) / 12,
                **options,
            ),
            twist=Spring.of(
                p.lateral_stiffness * p.disc_radius**2, mass * p.disc_radius**2 / 2, **options
            ),
            half_thickness=p.disc_thickness / 2,
            weight=mass * GRAVITY,
            sensor_radius=p.sensor_radius,
        )

    def solve(
        self,
        wrist: tuple[np.ndarray, np.ndarray],
        disc: tuple[Vector, list[list[float]], Vector, Vector],
        known: tuple[Vector, Vector],
    ) -> tuple[Vector, Vector, tuple[float, float, float, float]]:
        """The mount's force and torque on the disc over the next step, and the sensor loads.

        Parameters
        ----------
        wrist : (3,) float, (3, 3) float
            The wrist's pose: where the face centre sits unloaded, and its frame.
        disc : tuple
            The disc's centre ``(3,)``, frame (nested lists, 3 x 3), velocity and spin ``(3,)``.
        known : (3,) float, (3,) float
            Loads the step knows of (contacts, the magnet's reaction), force and moment about
            the disc's centre; they enter the implicit solve, so that they deflect the springs
            by exactly load / stiffness.

        Returns
        -------
        force, torque : (3,) float
            World frame, the force at the disc's centre.
        loads : (4,) float
            The sensors' loads (up, down, left, right; N, compression > 0).
        """
        position, rotation = wrist
        centre, frame, velocity, spin = disc
        axis = tuple(rotation[:, 2].tolist())
        anchor = add(tuple(position.tolist()), scale(axis, self.half_thickness))
        offset = sub(centre, anchor)
        turn = rotation_vector((rotation.T @ np.array(frame)).tolist())
        spring_turn = tuple((rotation @ np.array(turn)).tolist())
        offset_along, velocity_along = along(axis, offset), along(axis, velocity)
        turn_twist, spin_twist = along(axis, spring_turn), along(axis, spin)
        load = (known[0][0] + 0.0, known[0][1] + 0.0, known[0][2] + -self.weight)
        moment = known[1]
        load_along, moment_twist = along(axis, load), along(axis, moment)
        axial = self.axial.force(offset_along, velocity_along, load_along)
        force = add(
            axial,
            self.lateral.force(
                sub(offset, offset_along), sub(velocity, velocity_along), sub(load, load_along)
            ),
        )
        tilt = self.tilt.force(
            sub(spring_turn, turn_twist), sub(spin, spin_twist), sub(moment, moment_twist)
        )
        # What the sensors transmit is what they read: the axial force shared evenly, the
        # tilting moment as a difference across each pair (least-norm split).
        compression = -dot(axial, axis)
        m_x, m_y = (rotation[:, :2].T @ np.array(tilt)).tolist()
        pair = 2 * self.sensor_radius
        share = compression / 4
        loads = (share + m_y / pair, share + -m_y / pair, share + -m_x / pair, share + m_x / pair)
        torque = add(tilt, self.twist.force(turn_twist, spin_twist, moment_twist))
        return force, torque, loads
