"""The end effector in pybullet: an electromagnet disc on four force sensors, and a depth camera.

The disc (paper, Figure 7) is a dynamic cylinder held by a fixed constraint to a commanded
wrist pose. The constraint's force is capped (``wrist_max_force``), which models the arm's
compliant wrist: pressing into a pile saturates at that force instead of crushing it.

Force sensors. Four axial sensors sit in a cross between the disc's back face and the wrist,
at ``(+r, 0)`` (up), ``(-r, 0)`` (down), ``(0, +r)`` (left), ``(0, -r)`` (right) in the disc
frame (``z`` from the magnet face towards the wrist). Every 4th physics step the external
wrench on the disc (contact normal forces, the reaction of the magnet's pull, the disc's
weight) is reduced to its axial force ``P`` and tilting moments ``M_x, M_y`` about the sensor
plane's centre and shared over the sensors by the least-norm statically equivalent split::

    up = P/4 - M_y/(2r)   down = P/4 + M_y/(2r)   left = P/4 + M_x/(2r)   right = P/4 - M_x/(2r)

(friction at the face is left out: axial sensors do not see shear). A contact on the face acts
at the centre of the face rays (below) whose surface is within 0.5 mm (the footprint), since
Bullet's four manifold points would put a flush contact's centre of pressure anywhere; a
contact off the face (its rim) keeps Bullet's points. The loads are averaged
over each 0.2 s window and read at 5 Hz (paper) as ``raw = gain * (preload + load) + noise``,
with a fixed per-sensor gain spread (the placement imbalance the paper's calibration removes).

Magnet. When energised, rays leave points of the magnet face (its centre and rings of
``magnet_rings`` points) along the disc's axis, up to ``magnet_range``. Each ray that first
meets an instrument pulls it towards the disc at the hit point with
``magnet_force / rays * min(1, thickness / saturation_thickness) / (1 + gap / gap_scale)^2``:
the steep fall-off of an electromagnet's pull with the air gap, and the saturation of thin
steel (a thin part carries less flux, so a 1.5 mm scalpel is pulled less than a 4 mm
retractor); the reaction acts on the disc.
Steel shields what lies behind it (first hit only), but neighbours under the face within range
are pulled too, so a tight pile can lift several instruments.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pybullet as pb

SENSORS: tuple[str, ...] = ("up", "down", "left", "right")
GRAVITY = 9.81
DISC_GROUP = 4  # collision group of the magnet disc
RAY_BACKSET = 0.002  # face rays start this far inside the disc, to see touching steel
CONTACT_GAP = 0.0005  # a face ray whose surface is this close is part of the contact footprint
LOAD_EVERY = 4  # the sensors' loads are computed every 4th physics step and averaged
CAST_EVERY = 2  # the energised magnet's rays are recast every 2nd step (1/240 s), reused between
SCENE_GROUPS = 1 | 2  # Bullet's default groups of dynamic and static bodies


@dataclass(frozen=True)
class RigParams:
    """Physical parameters of the end effector (``cfg.grasp.rig``; SI units)."""

    time_step: float
    sample_hz: float
    disc_radius: float
    disc_thickness: float
    disc_mass: float
    sensor_radius: float
    sensor_preload: float
    sensor_gain_spread: float
    sensor_noise: float
    wrist_max_force: float
    magnet_force: float
    magnet_gap_scale: float
    magnet_range: float
    magnet_rings: tuple[int, ...]
    saturation_thickness: float
    solver_iterations: int

    @property
    def steps_per_sample(self) -> int:
        """Physics steps per 5 Hz sensor sample."""
        return int(round(1.0 / (self.sample_hz * self.time_step)))

    @classmethod
    def from_config(cls, cfg) -> RigParams:
        """Build from the ``grasp.rig`` config node (any mapping with these keys)."""
        values = {key: cfg[key] for key in cls.__dataclass_fields__}
        values = {key: float(value) for key, value in values.items() if key not in cls._INTEGERS}
        values["magnet_rings"] = tuple(int(n) for n in cfg["magnet_rings"])
        values["solver_iterations"] = int(cfg["solver_iterations"])
        return cls(**values)

    _INTEGERS = ("magnet_rings", "solver_iterations")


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


def frame_from_axis(axis: np.ndarray, roll_reference: np.ndarray | None = None) -> np.ndarray:
    """A rotation matrix ``(3, 3)`` whose third column is the unit vector `axis`.

    The first column (the "up" sensor's direction) is the component of `roll_reference`
    (default world ``x``) perpendicular to `axis`.
    """
    z = np.asarray(axis, dtype=float)
    z = z / np.linalg.norm(z)
    reference = np.array([1.0, 0.0, 0.0]) if roll_reference is None else np.asarray(roll_reference)
    x = reference - z * (reference @ z)
    if np.linalg.norm(x) < 1e-6:
        x = np.array([0.0, 1.0, 0.0]) - z * z[1]
    x = x / np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


def rotation_quaternion(rotation: np.ndarray) -> tuple[float, float, float, float]:
    """The pybullet quaternion ``(x, y, z, w)`` of a rotation matrix."""
    m = rotation
    w = np.sqrt(max(0.0, 1 + m[0, 0] + m[1, 1] + m[2, 2])) / 2
    x = np.copysign(np.sqrt(max(0.0, 1 + m[0, 0] - m[1, 1] - m[2, 2])) / 2, m[2, 1] - m[1, 2])
    y = np.copysign(np.sqrt(max(0.0, 1 - m[0, 0] + m[1, 1] - m[2, 2])) / 2, m[0, 2] - m[2, 0])
    z = np.copysign(np.sqrt(max(0.0, 1 - m[0, 0] - m[1, 1] + m[2, 2])) / 2, m[1, 0] - m[0, 1])
    return (float(x), float(y), float(z), float(w))


class EndEffector:
    """The magnet disc and its sensors in pybullet `client`, driven by a commanded face pose.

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
        Initial face-centre position and disc frame.
    """

    def __init__(
        self,
        client: int,
        params: RigParams,
        steel: dict[int, float],
        gains: np.ndarray,
        noise: np.random.Generator,
        position: np.ndarray,
        rotation: np.ndarray,
    ) -> None:
        self.client, self.params, self.steel = client, params, dict(steel)
        self.gains, self._noise = np.asarray(gains, dtype=float), noise
        self.magnet_on = False
        self.time = 0.0
        self.position, self.rotation = np.asarray(position, float), np.asarray(rotation, float)
        shape = pb.createCollisionShape(
            pb.GEOM_CYLINDER,
            radius=params.disc_radius,
            height=params.disc_thickness,
            physicsClientId=client,
        )
        centre, quaternion = self._body_pose(self.position, self.rotation)
        self.body = pb.createMultiBody(
            params.disc_mass,
            shape,
            basePosition=centre,
            baseOrientation=quaternion,
            physicsClientId=client,
        )
        pb.changeDynamics(self.body, -1, lateralFriction=0.5, physicsClientId=client)
        # Its own collision group, so that the magnet's rays (which start inside it) skip it.
        pb.setCollisionFilterGroupMask(self.body, -1, DISC_GROUP, -1, physicsClientId=client)
        self.constraint = pb.createConstraint(
            self.body,
            -1,
            -1,
            -1,
            pb.JOINT_FIXED,
            [0, 0, 0],
            [0, 0, 0],
            centre,
            childFrameOrientation=quaternion,
            physicsClientId=client,
        )
        pb.changeConstraint(
            self.constraint, maxForce=params.wrist_max_force, physicsClientId=client
        )
        rings = [(0.0, 1)] + [
            (params.disc_radius * (k + 1) / len(params.magnet_rings) * 0.9, n)
            for k, n in enumerate(params.magnet_rings)
        ]
        self._ray_points = np.array(
            [
                [rho * np.cos(2 * np.pi * j / n), rho * np.sin(2 * np.pi * j / n), 0.0]
                for rho, n in rings
                for j in range(n)
            ]
        )

    def _body_pose(self, position, rotation):
        centre = position + rotation[:, 2] * self.params.disc_thickness / 2
        return centre.tolist(), rotation_quaternion(rotation)

    def actual_face(self) -> tuple[np.ndarray, np.ndarray]:
        """The disc's actual face-centre position ``(3,)`` and frame ``(3, 3)``."""
        centre, quaternion = pb.getBasePositionAndOrientation(
            self.body, physicsClientId=self.client
        )
        rotation = np.array(pb.getMatrixFromQuaternion(quaternion)).reshape(3, 3)
        return np.array(centre) - rotation[:, 2] * self.params.disc_thickness / 2, rotation

    def _cast(self) -> list[tuple[int, float, np.ndarray]]:
        # (body hit or -1, gap in m, world hit point) for each face ray, first hit only.
        p = self.params
        face, rotation = self.actual_face()
        axis = rotation[:, 2]
        starts = face + self._ray_points @ rotation.T + axis * RAY_BACKSET
        ends = starts - axis * (p.magnet_range + RAY_BACKSET)
        hits = pb.rayTestBatch(
            starts.tolist(),
            ends.tolist(),
            collisionFilterMask=SCENE_GROUPS,
            physicsClientId=self.client,
        )
        return [
            (
                hit[0],
                max(0.0, hit[2] * (p.magnet_range + RAY_BACKSET) - RAY_BACKSET),
                np.array(hit[3]),
            )
            for hit in hits
        ]

    def _apply_magnet(self, hits) -> list[tuple[np.ndarray, np.ndarray]]:
        # Pull the instruments the rays meet; returns [(reaction on the disc, world point)].
        p = self.params
        axis = self.actual_face()[1][:, 2]
        per_ray = p.magnet_force / len(self._ray_points)
        reactions = []
        for body, gap, point in hits:
            if body not in self.steel:
                continue
            saturation = min(1.0, self.steel[body] / p.saturation_thickness)
            force = axis * per_ray * saturation / (1.0 + gap / p.magnet_gap_scale) ** 2
            pb.applyExternalForce(
                body,
                -1,
                force.tolist(),
                point.tolist(),
                pb.WORLD_FRAME,
                physicsClientId=self.client,
            )
            pb.applyExternalForce(
                self.body,
                -1,
                (-force).tolist(),
                point.tolist(),
                pb.WORLD_FRAME,
                physicsClientId=self.client,
            )
            reactions.append((-force, point))
        return reactions

    def _sensor_loads(self, hits, reactions) -> np.ndarray:
        # Axial force and tilting moments on the disc -> the four sensor loads (module doc).
        p = self.params
        face, rotation = self.actual_face()
        axis = rotation[:, 2]
        plane = face + axis * p.disc_thickness
        forces = [np.array([0.0, 0.0, -p.disc_mass * GRAVITY])] + [f for f, _ in reactions]
        points = [face + axis * p.disc_thickness / 2] + [q for _, q in reactions]
        contacts = pb.getContactPoints(bodyA=self.body, physicsClientId=self.client)
        contact_force = np.zeros(3)
        for contact in contacts:
            contact_force += np.asarray(contact[7]) * contact[9]
        footprint = [k for k, (body, gap, _) in enumerate(hits) if body >= 0 and gap <= CONTACT_GAP]
        if contacts and footprint:
            # Bullet keeps at most four manifold points, which puts a flush face's centre of
            # pressure anywhere on it; the pressure is spread over the touching face instead.
            centre = self._ray_points[footprint].mean(axis=0) @ rotation.T + face
            forces.append(contact_force)
            points.append(centre)
        else:
            forces += [np.asarray(c[7]) * c[9] for c in contacts]
            points += [np.asarray(c[5]) for c in contacts]
        forces, arms = np.array(forces), np.array(points) - plane
        moment = (
            arms[:, [1, 2, 0]] * forces[:, [2, 0, 1]] - arms[:, [2, 0, 1]] * forces[:, [1, 2, 0]]
        ).sum(axis=0)
        axial = axis @ forces.sum(axis=0)
        m_x, m_y = rotation[:, 0] @ moment, rotation[:, 1] @ moment
        r = p.sensor_radius
        return np.array(
            [
                axial / 4 - m_y / (2 * r),
                axial / 4 + m_y / (2 * r),
                axial / 4 + m_x / (2 * r),
                axial / 4 - m_x / (2 * r),
            ]
        )

    def sample(self, target: Callable[[float], tuple[np.ndarray, np.ndarray]]) -> np.ndarray:
        """Advance one sensor period following `target` and return the raw readings ``(4,)``.

        Parameters
        ----------
        target : callable
            ``target(s)`` for ``s`` in ``(0, 1]`` across the period gives the commanded face
            position ``(3,)`` and frame ``(3, 3)``.
        """
        steps = self.params.steps_per_sample
        loads, reads, hits = np.zeros(4), 0, []
        for k in range(1, steps + 1):
            self.position, self.rotation = target(k / steps)
            centre, quaternion = self._body_pose(self.position, self.rotation)
            pb.changeConstraint(
                self.constraint,
                jointChildPivot=centre,
                jointChildFrameOrientation=quaternion,
                maxForce=self.params.wrist_max_force,
                physicsClientId=self.client,
            )
            read = k % LOAD_EVERY == 0
            if read or (self.magnet_on and (k % CAST_EVERY == 0 or not hits)):
                hits = self._cast()
            reactions = self._apply_magnet(hits) if self.magnet_on else []
            pb.stepSimulation(physicsClientId=self.client)
            if read:
                loads += self._sensor_loads(hits, reactions)
                reads += 1
        self.time += steps * self.params.time_step
        noise = self._noise.normal(0.0, self.params.sensor_noise, 4)
        return self.gains * (self.params.sensor_preload + loads / reads) + noise

    def hold(self) -> np.ndarray:
        """One sensor period at the current commanded pose."""
        position, rotation = self.position.copy(), self.rotation.copy()
        return self.sample(lambda s: (position, rotation))

    def move(self, position: np.ndarray, rotation: np.ndarray) -> np.ndarray:
        """One sensor period moving linearly (position) and by slerp (frame) to the new pose."""
        start_position, start_rotation = self.position.copy(), self.rotation.copy()
        relative = start_rotation.T @ rotation
        angle = np.arccos(np.clip((np.trace(relative) - 1) / 2, -1.0, 1.0))
        if angle < 1e-9:
            axis = np.array([0.0, 0.0, 1.0])
        else:
            axis = np.array(
                [
                    relative[2, 1] - relative[1, 2],
                    relative[0, 2] - relative[2, 0],
                    relative[1, 0] - relative[0, 1],
                ]
            ) / (2 * np.sin(angle))

        def target(s: float) -> tuple[np.ndarray, np.ndarray]:
            return (
                start_position + s * (np.asarray(position) - start_position),
                start_rotation @ axis_angle(axis, s * angle),
            )

        return self.sample(target)


def axis_angle(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rotation matrix ``(3, 3)`` of `angle` radians about the unit vector `axis` (Rodrigues)."""
    x, y, z = np.asarray(axis, dtype=float) / max(np.linalg.norm(axis), 1e-12)
    k = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


def heightmap(
    client: int,
    bodies: list[int],
    *,
    centre: tuple[float, float],
    size: tuple[float, float],
    resolution: float,
) -> tuple[np.ndarray, np.ndarray, dict]:
    """A top-down height image of the scene by ray casting (the rig's depth camera).

    Parameters
    ----------
    client : int
    bodies : list of int
        The instruments; the returned label image says which one each pixel sees.
    centre : (float, float), keyword-only
        World ``(x, y)`` of the image centre, metres.
    size : (float, float), keyword-only
        ``(width along x, height along y)`` in metres.
    resolution : float, keyword-only
        Metres per pixel.

    Returns
    -------
    height : (H, W) float64
        Height above the tray in metres (0 where the ray meets the tray).
    label : (H, W) int64
        Index into `bodies` of the instrument seen, -1 for none.
    geometry : dict
        ``{"x0", "y0", "resolution"}``: pixel ``(r, c)`` is world
        ``(x0 + c * resolution, y0 - r * resolution)`` (row 0 is the back of the tray, so the
        robot is at the image's bottom, as in the dataset's camera view).
    """
    cols, rows = int(round(size[0] / resolution)), int(round(size[1] / resolution))
    x0 = centre[0] - size[0] / 2 + resolution / 2
    y0 = centre[1] + size[1] / 2 - resolution / 2
    xs = x0 + np.arange(cols) * resolution
    ys = y0 - np.arange(rows) * resolution
    grid_x, grid_y = np.meshgrid(xs, ys)
    top, bottom = 0.2, -0.02
    starts = np.column_stack([grid_x.ravel(), grid_y.ravel(), np.full(grid_x.size, top)])
    ends = starts.copy()
    ends[:, 2] = bottom
    height = np.zeros(grid_x.size)
    label = np.full(grid_x.size, -1, dtype=np.int64)
    index = {body: i for i, body in enumerate(bodies)}
    chunk = 16384  # pybullet caps a batch's size
    for begin in range(0, len(starts), chunk):
        hits = pb.rayTestBatch(
            starts[begin : begin + chunk].tolist(),
            ends[begin : begin + chunk].tolist(),
            collisionFilterMask=SCENE_GROUPS,
            physicsClientId=client,
        )
        for offset, hit in enumerate(hits):
            if hit[0] >= 0:
                height[begin + offset] = max(0.0, hit[3][2])
                label[begin + offset] = index.get(hit[0], -1)
    geometry = {"x0": float(x0), "y0": float(y0), "resolution": float(resolution)}
    return height.reshape(rows, cols), label.reshape(rows, cols), geometry
