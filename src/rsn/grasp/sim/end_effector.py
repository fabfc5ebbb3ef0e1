"""The end effector in pybullet: an electromagnet disc floating on four force sensors.

The disc (paper, Figure 7) is a dynamic cylinder; the four axial force sensors sit in a cross
between its back face and the wrist, at ``(+r, 0)`` (up), ``(-r, 0)`` (down), ``(0, +r)``
(left), ``(0, -r)`` (right) in the disc frame (``z`` from the face towards the wrist;
:mod:`rsn.grasp.sim.geometry`). Each sensor with its rubber actuator puck is an axial spring
(``sensor_stiffness``, N/m; a force-sensing resistor under a puck travels a few tenths of a
millimetre at a newton), so the disc rides on the wrist with an axial stiffness ``4 k`` and a
tilt stiffness ``2 k r**2``. A stiff lateral and torsional spring stands for the mount's guide.
The wrist itself is commanded kinematically (``position``, ``rotation``); it is compliant only
in that the arm keeps its force limit. At every guard read whose mean summed sensor load
exceeds ``wrist_max_force`` the wrist gives way along its axis by the excess over the mount's
axial stiffness (at most ``wrist_give_speed``) and, while at the limit, does not advance along
its axis (an integral admittance with a guarded stop); it comes back as the load falls.
``wrist_position`` is where the wrist is; :meth:`EndEffector.rebase` makes that the command.
``peak_load`` keeps the largest read's load since it was last reset.

What a sensor reads is its spring's force: ``raw = gain * (preload + k * compression) +
noise``, with a fixed per-sensor gain spread (the placement imbalance the paper's calibration
removes). Pressed flush on a surface, the disc tilts on its springs by the angle between the
wrist and the surface, so the up/down and left/right differences measure that tilt
(:func:`rsn.grasp.control.forces.face_tilt`); beyond ``P r / (2 k r_s**2)`` for a press ``P`` the
disc rests on its rim and the difference only tells the direction.

Magnet (:mod:`rsn.grasp.sim.magnet`): face elements (equal-area rings) cast rays along the axis
up to ``reach``; each element facing steel pulls it at the hit point and the reaction acts on
the disc; a part the magnet holds passes a share of the flux on to the steel touching it.

Sampling. Physics runs at ``time_step``; the loads are read at ``guard_hz`` (the guarded
move's loop, :mod:`rsn.grasp.control.motions`) and averaged over each ``sample_hz`` (paper: 5 Hz)
period for the logged trace.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pybullet as pb

from rsn.grasp.sim.geometry import matrix, matrix_rows, quaternion
from rsn.grasp.sim.magnet import Magnet
from rsn.grasp.sim.mount import Mount
from rsn.grasp.sim.vec3 import Vector, add
from rsn.grasp.sim.world import RigParams

SENSORS: tuple[str, ...] = ("up", "down", "left", "right")
SENSOR_DIRECTIONS = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])
DISC_GROUP = 4  # collision group of the magnet disc (its own rays skip it)
SCENE_GROUPS = 1 | 2  # Bullet's default groups of dynamic and static bodies
RAY_BACKSET = 0.002  # face rays start this far inside the disc, to see touching steel
MAGNET_EVERY = 2  # the energised magnet's rays are recast every 2nd physics step
_ZERO = (0.0, 0.0, 0.0)


def face_elements(radius: float, rings: int) -> tuple[np.ndarray, np.ndarray]:
    """Points ``(N, 2)`` of the face (disc frame) and their area shares ``(N,)`` (sum 1).

    A centre point and rings ``k = 1..rings`` of ``6 k`` points at the middle of annuli of
    equal width, each point the share of its annulus.
    """
    points, areas = [np.zeros(2)], [(0.5 / (rings + 0.5)) ** 2]
    for k in range(1, rings + 1):
        rho = radius * k / (rings + 0.5)
        share = ((k + 0.5) ** 2 - (k - 0.5) ** 2) / (rings + 0.5) ** 2 / (6 * k)
        for j in range(6 * k):
            angle = 2 * np.pi * (j + 0.5 * (k % 2)) / (6 * k)
            points.append(rho * np.array([np.cos(angle), np.sin(angle)]))
            areas.append(share)
    return np.array(points), np.array(areas)


@dataclass
class FaceContact:
    """What the face's rays see: per element the body hit (-1 none) and the gap (m, inf none)."""

    bodies: np.ndarray
    gaps: np.ndarray
    points: np.ndarray


class EndEffector:
    """The magnet disc on its sensor springs in pybullet `client`, following a wrist pose.

    Parameters
    ----------
    client : int
        pybullet physics client (DIRECT mode).
    params : RigParams
    steel : dict of int to float
        Body ids the magnet attracts, with their steel thickness in metres.
    gains : (4,) float
        Per-sensor gains (up, down, left, right).
    noise : numpy.random.Generator
        Stream for the sensors' read-out noise.
    position, rotation : (3,) float, (3, 3) float
        Initial wrist pose: where the face centre sits unloaded, and the frame.
    """

    def __init__(self, client, params: RigParams, steel, gains, noise, position, rotation):
        self.client, self.params, self.steel = client, params, dict(steel)
        self.gains, self.noise = np.asarray(gains, dtype=float), noise
        self._points, self._areas = face_elements(params.disc_radius, params.face_rings)
        self._hits: FaceContact | None = None
        self._loads = (0.0, 0.0, 0.0, 0.0)
        self.time = 0.0
        self.position = np.asarray(position, dtype=float)
        self.rotation = np.asarray(rotation, dtype=float)
        shape = pb.createCollisionShape(
            pb.GEOM_CYLINDER,
            radius=params.disc_radius,
            height=params.disc_thickness,
            physicsClientId=client,
        )
        centre = self.position + self.rotation[:, 2] * params.disc_thickness / 2
        self.body = pb.createMultiBody(
            params.disc_mass,
            shape,
            basePosition=centre.tolist(),
            baseOrientation=quaternion(self.rotation),
            physicsClientId=client,
        )
        pb.changeDynamics(
            self.body,
            -1,
            lateralFriction=params.face_friction,
            linearDamping=0.0,
            angularDamping=0.0,
            physicsClientId=client,
        )
        pb.setCollisionFilterGroupMask(self.body, -1, DISC_GROUP, -1, physicsClientId=client)
        self.magnet = Magnet(client, self.body, params.magnet, self.steel, self._areas)
        self.magnet_on = False
        self._springs = Mount.from_params(params)
        self._axial = 4 * params.sensor_stiffness
        # How far the force-limited arm has given way along the axis (m, module doc).
        self.give = 0.0
        # The largest guard read's mean summed axial load so far (N), the read under way, and
        # whether the last read was at the limit.
        self.peak_load = 0.0
        self._pressed, self._pressed_steps = 0.0, 0
        self._limited = False

    # -- state -------------------------------------------------------------------------------
    @property
    def wrist_position(self) -> np.ndarray:
        """Where the wrist is ``(3,)``: the commanded `position`, backed off along the axis by
        what the force-limited arm has given way (``give``, m)."""
        return self.position + self.rotation[:, 2] * self.give

    def rebase(self) -> None:
        """Take where the wrist is as its command: fold ``give`` into `position` (no motion).

        A motion planned from here (:func:`rsn.grasp.control.motions.travel`, ``hold``) then starts
        where the arm stopped, not where it was told to go.
        """
        self.position, self.give = self.wrist_position, 0.0

    def actual_face(self) -> tuple[np.ndarray, np.ndarray]:
        """The disc's face-centre position ``(3,)`` and frame ``(3, 3)`` now."""
        centre, orientation = pb.getBasePositionAndOrientation(
            self.body, physicsClientId=self.client
        )
        rotation = matrix(orientation)
        return np.asarray(centre) - rotation[:, 2] * self.params.disc_thickness / 2, rotation

    def face_contact(self) -> FaceContact:
        """Cast the face's rays (first hit only) and return what they see."""
        return self._cast(*self.actual_face())

    def _cast(self, face: np.ndarray, rotation: np.ndarray) -> FaceContact:
        p = self.params
        axis = rotation[:, 2]
        starts = face + self._points @ rotation[:, :2].T + axis * RAY_BACKSET
        length = p.magnet.reach + RAY_BACKSET
        hits = pb.rayTestBatch(
            starts.tolist(),
            (starts - axis * length).tolist(),
            collisionFilterMask=SCENE_GROUPS,
            physicsClientId=self.client,
        )
        bodies, _, fractions, points, _ = zip(*hits, strict=True)
        bodies = np.array(bodies)
        gaps = np.array(fractions) * length - RAY_BACKSET
        gaps[bodies < 0] = np.inf
        return FaceContact(bodies, gaps, np.array(points))

    def loads(self) -> np.ndarray:
        """The four sensors' loads ``(4,)`` (N, compression > 0) at the last physics step."""
        return np.array(self._loads)

    def read(self, loads: np.ndarray) -> np.ndarray:
        """Raw readings ``(4,)`` of sensor loads ``(4,)``: gains, preload and read-out noise."""
        noise = self.noise.normal(0.0, self.params.sensor_noise, 4)
        return self.gains * (self.params.sensor_preload + loads) + noise

    # -- physics -----------------------------------------------------------------------------
    def _mount(self, known: tuple[Vector, Vector]) -> None:
        # The sensors' springs and the mount's guide between wrist and disc (rsn.grasp.sim.mount).
        centre, orientation = pb.getBasePositionAndOrientation(
            self.body, physicsClientId=self.client
        )
        velocity, spin = pb.getBaseVelocity(self.body, physicsClientId=self.client)
        disc = (centre, matrix_rows(orientation), velocity, spin)
        wrist = (self.wrist_position, self.rotation)
        force, torque, self._loads = self._springs.solve(wrist, disc, known)
        pb.applyExternalForce(self.body, -1, force, centre, pb.WORLD_FRAME, self.client)
        pb.applyExternalTorque(self.body, -1, torque, pb.WORLD_FRAME, self.client)

    @property
    def magnet_on(self) -> bool:
        """Whether the magnet is energised; switching it off lets go of what it holds."""
        return self._magnet_on

    @magnet_on.setter
    def magnet_on(self, value: bool) -> None:
        self._magnet_on = bool(value)
        if not value:
            self.magnet.release()

    def _pull(self, recast: bool) -> tuple[Vector, Vector]:
        # actual_face and its inverse, in floats (rsn.grasp.sim.vec3): the disc's centre as the
        # face position plus half the thickness, rounded as before.
        centre, orientation = pb.getBasePositionAndOrientation(
            self.body, physicsClientId=self.client
        )
        rows, thickness = matrix_rows(orientation), self.params.disc_thickness
        axis = (rows[0][2], rows[1][2], rows[2][2])
        face = tuple(c - a * thickness / 2 for c, a in zip(centre, axis, strict=True))
        if recast or self._hits is None:
            self._hits = self._cast(np.array(face), np.array(rows))
            self.magnet.update(self._hits, axis, self.params.time_step * MAGNET_EVERY)
        centre = tuple(f + a * thickness / 2 for f, a in zip(face, axis, strict=True))
        return self.magnet.apply(self._hits, axis, centre, self.params.time_step)

    def _contact_wrench(self) -> tuple[Vector, Vector]:
        # The last step's contact forces on the disc and their moment about its centre: a
        # load the mount's implicit step knows of, so that the springs meet a contact with
        # their own stiffness (unknown, it would see one softened by the step, many times over).
        # Summed in Python floats in numpy's order (the same sums, bit for bit, without the
        # cost of small arrays: this runs every physics step).
        contacts = pb.getContactPoints(bodyA=self.body, physicsClientId=self.client)
        if not contacts:
            return _ZERO, _ZERO
        cx, cy, cz = pb.getBasePositionAndOrientation(self.body, physicsClientId=self.client)[0]
        fx = fy = fz = mx = my = mz = 0.0
        for c in contacts:
            if c[2] in self.magnet.held:  # carried rigidly: its load comes through the magnet
                continue
            (nx, ny, nz), (ax, ay, az), (bx, by, bz) = c[7], c[11], c[13]
            f0 = c[9] * nx + c[10] * ax + c[12] * bx
            f1 = c[9] * ny + c[10] * ay + c[12] * by
            f2 = c[9] * nz + c[10] * az + c[12] * bz
            r0, r1, r2 = c[5][0] - cx, c[5][1] - cy, c[5][2] - cz
            fx, fy, fz = fx + f0, fy + f1, fz + f2
            mx, my, mz = (
                mx + (r1 * f2 - r2 * f1),
                my + (r2 * f0 - r0 * f2),
                mz + (r0 * f1 - r1 * f0),
            )
        return (fx, fy, fz), (mx, my, mz)

    def _react(self, force: Vector, moment: Vector) -> None:
        # The magnet's reaction (its pulls, the held parts' weight) acts on the disc: unlike
        # gravity and contacts, pybullet does not apply it by itself.
        centre, _ = pb.getBasePositionAndOrientation(self.body, physicsClientId=self.client)
        pb.applyExternalForce(self.body, -1, force, centre, pb.WORLD_FRAME, self.client)
        pb.applyExternalTorque(self.body, -1, moment, pb.WORLD_FRAME, self.client)

    def step(self, steps: int) -> np.ndarray:
        """Advance `steps` physics steps at the current wrist pose; mean sensor loads ``(4,)``."""
        up = down = left = right = 0.0
        for k in range(steps):
            force, moment = self._contact_wrench()
            if self.magnet_on:
                pull, pull_moment = self._pull(recast=k % MAGNET_EVERY == 0)
                force, moment = add(force, pull), add(moment, pull_moment)
                self._react(pull, pull_moment)
            self._mount((force, moment))
            self.magnet.carry()
            pb.stepSimulation(physicsClientId=self.client)
            loads = self._loads
            self._limit_force(loads[0] + loads[1] + loads[2] + loads[3])
            up, down = up + loads[0], down + loads[1]
            left, right = left + loads[2], right + loads[3]
        self.time += steps * self.params.time_step
        return np.array([up, down, left, right]) / steps

    def _limit_force(self, pressed: float) -> None:
        # The arm's force limit (module doc), at its control rate: each guard read's mean
        # axial load beyond wrist_max_force backs the wrist off by the excess over the mount's
        # axial stiffness, at most wrist_give_speed (a physics step alone alternates by several
        # newtons in fast moves; an unbounded retreat would kick a jammed disc on its springs).
        self._pressed += pressed
        self._pressed_steps += 1
        if self._pressed_steps == self.params.steps_per_read:
            mean = self._pressed / self._pressed_steps
            most = self.params.wrist_give_speed / self.params.guard_hz
            excess = (mean - self.params.wrist_max_force) / self._axial
            self.give = max(0.0, self.give + float(np.clip(excess, -most, most)))
            self._limited = mean >= self.params.wrist_max_force
            self.peak_load = max(self.peak_load, mean)
            self._pressed, self._pressed_steps = 0.0, 0

    def follow(
        self, target: Callable[[float], tuple[np.ndarray, np.ndarray]], reads: int
    ) -> list[tuple[float, np.ndarray]]:
        """Move the wrist along ``target(s)``, ``s`` in ``(0, 1]``, over `reads` guard reads.

        Returns ``(time, loads)`` per read period: its end time (s) and mean loads ``(4,)``.
        """
        out = []
        for k in range(1, reads + 1):
            position, self.rotation = target(k / reads)
            if self._limited:  # at the limit the arm does not advance further along its axis
                advance = -float(self.rotation[:, 2] @ (position - self.position))
                self.give += max(advance, 0.0)
            self.position = position
            loads = self.step(self.params.steps_per_read)
            out.append((self.time, loads))
        return out
