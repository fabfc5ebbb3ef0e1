"""The electromagnet as a magnetic circuit: pull from gap, contact area and steel thickness.

A pot electromagnet drives a flux through its poles, the air gap and the part it holds; with
the iron's reluctance written as an equivalent gap ``g0``, the flux density a face element
sees across a gap ``g`` is ``B = B0 / (1 + g / g0)`` and its pull is ``B**2 dA / (2 mu0)``.
Written with the datasheet's holding force ``F0 = B0**2 A / (2 mu0)`` on thick steel at zero
gap, element ``i`` (area ``A_i`` of the face ``A``) pulls with::

    F_i = material * F0 * (A_i / A) * (B_i / B0)**2

Saturation in thin steel. The flux a part carries is capped by its cross-section: through a
part of thickness ``t`` at most ``B0 A min(1, t / saturation_thickness)``; when the elements
over one part ask for more, their ``B_i`` are scaled down together, so the pull falls with the
square of that share.

Current. The coil's current ``I`` drives the flux below saturation (``B`` grows with ``I``),
so every pull, on a face element or propagated, is scaled by the current share
``(I / I_max)**2`` (:attr:`Magnet.current`, 1 by default: full current, the rating above). The
saturation cap stays the one at full current (a saturated thin part would lose less than the
square at a lower current; this reading errs on the side of a weaker hold).

Holding (:class:`Magnet`): a part seated on the face holds until its load exceeds the pull
along the axis or ``friction * pull`` across it (shear through friction).

Flux propagation (paper, "Reactive Grasping Experiment": the force "was propagated to near-by
instruments ... better contact resulted in a stronger electromagnetic force"): steel touching
a part the magnet holds is pulled towards that part with ``propagation_force * flux / (B0 A)``,
i.e. in proportion to the flux through the held part (one hop). That is the pull on the
touching part in all, whatever the number of contact points the solver gives the touch, and
its reaction is part of the held part's load (what the disc, and so the sensors, carry).

The numbers (``cfg.grasp.rig.magnet``) against a catalogue part of this size: a 20 mm x 15 mm
12 V DC holding electromagnet is rated 25 N (2.5 kg) on thick mild steel at zero gap; small
holding magnets lose about half their force at a few tenths of a millimetre of air gap
(``g0 = 0.6 mm`` puts half at 0.25 mm, a tenth at 1.3 mm); martensitic stainless steel
(AISI 420, the instruments) holds about 0.7 of what mild steel does. Full flux through a
part needs ``t >= B0 r_pole / (2 B_sat)``, about 1 mm for a 4 mm pole at 0.6 T into steel
saturating at 1.2 T, so a 1.5 mm scalpel is not yet saturated; a thinner part would be.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pybullet as pb

from rsn.grasp.sim import vec3 as v3
from rsn.grasp.sim.vec3 import Vector

GRAVITY = 9.81


@dataclass(frozen=True)
class MagnetParams:
    """The magnet's circuit constants (``cfg.grasp.rig.magnet``; SI units)."""

    holding_force: float
    gap_scale: float
    material: float
    saturation_thickness: float
    friction: float
    propagation_force: float
    reach: float

    @classmethod
    def from_config(cls, cfg) -> MagnetParams:
        """Build from a mapping with these keys."""
        return cls(**{key: float(cfg[key]) for key in cls.__dataclass_fields__})


def element_pulls(
    gaps: np.ndarray, areas: np.ndarray, parts: np.ndarray, thickness: dict[int, float], params
) -> tuple[np.ndarray, dict[int, float]]:
    """Pull of each face element on the part it faces, and each part's share of full flux.

    Parameters
    ----------
    gaps : (N,) float
        Air gap of each face element to the steel it faces, metres (``inf``: none in reach).
    areas : (N,) float
        Element areas as fractions of the face (they sum to 1).
    parts : (N,) int
        Body id each element faces (-1 none).
    thickness : dict of int to float
        Steel thickness of each magnetic body, metres (bodies absent here are not steel).
    params : MagnetParams

    Returns
    -------
    pulls : (N,) float64
        Newtons, along the face axis, towards the face.
    flux : dict of int to float
        Flux through each part as a share of the magnet's full flux ``B0 A``.
    """
    gaps, areas, parts = np.asarray(gaps, float), np.asarray(areas, float), np.asarray(parts)
    density = np.zeros(len(gaps))
    steel = np.array([part in thickness for part in parts.tolist()], dtype=bool)
    if not steel.any():  # the common case, nothing in reach: no pull (and no numpy on none)
        return np.zeros(len(gaps)), {}
    density[steel] = 1.0 / (1.0 + np.maximum(gaps[steel], 0.0) / params.gap_scale)
    flux: dict[int, float] = {}
    for part in sorted(set(parts[steel].tolist())):  # np.unique's order, cheaper on few
        members = parts == part
        wanted = float(np.sum(density[members] * areas[members]))
        capacity = min(1.0, thickness[part] / params.saturation_thickness)
        if wanted > capacity:
            density[members] *= capacity / wanted
        flux[part] = min(wanted, capacity)
    pulls = params.material * params.holding_force * areas * density**2
    return pulls, flux


def holding_curve(gaps_mm: np.ndarray, params) -> np.ndarray:
    """Pull (N) of the whole face on thick steel at each air gap (mm): the datasheet curve."""
    gaps = np.asarray(gaps_mm, dtype=float) / 1000
    return params.material * params.holding_force / (1.0 + gaps / params.gap_scale) ** 2


class Magnet:
    """The energised magnet on the disc `disc` in pybullet `client`: pulls, holds, lets go.

    Holding. A part whose face elements touch (gap <= ``SEATED_GAP``) is *held*: it moves
    rigidly with the disc (its pose is set from the disc's every step, its velocity the
    disc's), so the hold is as stiff as a magnet's grip, which Bullet's soft joints are not.
    It comes off when its load exceeds what the circuit gave it as it seated (a carried part's
    gap no longer changes): the pull along the axis,
    ``friction * pull`` across it (datasheets quote about a fifth of the pull for a sliding
    load). The load is its weight, its inertia with the disc's acceleration, the contact
    forces of the steel it touches and, from each steel part flux propagation pulls towards
    it, that pull's reaction (Newton's third law: without it a part drawn up against the held
    one would push it, and the sensors, up). Parts across a gap are pulled by at most what closes
    half the gap in one step (a 15 g part under 5 N would jump a 0.2 mm gap many times over).
    The disc carries each held part's load (:meth:`apply`), so the sensors weigh what hangs.

    Parameters
    ----------
    client, disc : int
    params : MagnetParams
    steel : dict of int to float
        Magnetic bodies and their thickness (m).
    points, areas : (N, 2) float, (N,) float
        Face elements (disc frame) and their area shares.
    """

    SEATED_GAP = 0.0002

    def __init__(self, client, disc, params: MagnetParams, steel, areas) -> None:
        self.client, self.disc, self.params, self.steel = client, disc, params, steel
        self.areas = areas
        self.current = 1.0
        self.held: dict[int, tuple] = {}
        self.flux: dict[int, float] = {}
        self._pulls = np.zeros(len(areas))
        self._masses: dict[int, float] = {}
        self._loads: dict[int, Vector] = {}
        self._attractions: list[tuple[int, list, Vector]] = []
        self._velocity = (0.0, 0.0, 0.0)

    @property
    def current(self) -> float:
        """The coil current as a share of the rated current, in [0, 1]."""
        return self._current

    @current.setter
    def current(self, value: float) -> None:
        value = float(value)
        if not 0.0 <= value <= 1.0:
            raise ValueError(f"magnet current share {value}: must lie in [0, 1]")
        self._current, self._scale = value, value**2

    @property
    def attractions(self) -> list[tuple[int, list, Vector]]:
        """Flux propagation's pulls since the last update: ``(part, point, force (3,))`` per
        contact point of a steel part touching a held one (world frame, N)."""
        return list(self._attractions)

    def mass(self, body: int) -> float:
        """Mass of `body` (kg), cached."""
        if body not in self._masses:
            self._masses[body] = pb.getDynamicsInfo(body, -1, physicsClientId=self.client)[0]
        return self._masses[body]

    def release(self) -> None:
        """Switch off: let go of every held part."""
        self.held, self.flux, self._loads, self._attractions = {}, {}, {}, []

    def update(self, hits, axis: Vector, time_step: float) -> None:
        """Recompute the pulls from the face's rays `hits`; seat or let go of parts."""
        # Held parts keep the pull they seated with at full current (`held` values), so a
        # change of current acts on them at once. Loads in float 3-vectors (rsn.grasp.sim.vec3).
        full, self.flux = element_pulls(hits.gaps, self.areas, hits.bodies, self.steel, self.params)
        self._pulls = full * self._scale
        velocity = pb.getBaseVelocity(self.disc, physicsClientId=self.client)[0]
        acceleration = tuple(change / time_step for change in v3.sub(velocity, self._velocity))
        self._velocity = velocity
        disc_pose = pb.getBasePositionAndOrientation(self.disc, physicsClientId=self.client)
        inverse = pb.invertTransform(*disc_pose)
        self._loads, self._attractions = {}, []
        for body, (_, pull) in list(self.held.items()):
            load = v3.scale(v3.sub((0.0, 0.0, -GRAVITY), acceleration), self.mass(body))
            contacts = pb.getContactPoints(bodyA=body, physicsClientId=self.client)
            for contact in contacts:
                if contact[2] != self.disc:
                    load = v3.add(load, v3.scale(contact[7], contact[9]))
            attractions = self._attractions_of(body, contacts)
            for _, _, force in attractions:
                load = v3.sub(load, force)  # the touching steel pulls the held part back to it
            normal = -v3.dot(load, axis)  # pulling the part off the face
            across = v3.sub(load, v3.along(axis, load))
            shear = math.sqrt(v3.dot(across, across))
            pull = pull * self._scale
            if normal > pull or shear > self.params.friction * pull:
                del self.held[body]
            else:
                self._loads[body] = load
                self._attractions.extend(attractions)
        for body in sorted(set(hits.bodies[hits.gaps <= self.SEATED_GAP].tolist())):
            if body in self.steel and body not in self.held:
                pose = pb.getBasePositionAndOrientation(body, physicsClientId=self.client)
                pull = float(full[hits.bodies == body].sum())
                self.held[body] = (pb.multiplyTransforms(*inverse, *pose), pull)

    def apply(self, hits, axis: Vector, centre: Vector, time_step: float):
        """Pull the parts across a gap, carry the held ones; the reaction ``(force, moment)``
        on the disc (about `centre`), held parts' weight included (3-vectors as float tuples,
        :mod:`rsn.grasp.sim.vec3`: this runs every physics step)."""
        reaction, moment = (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
        dt2 = time_step**2
        for body in self.flux:
            if body in self.held:
                continue
            members = np.flatnonzero(hits.bodies == body)
            total = float(self._pulls[members].sum())
            if total <= 0:
                continue
            gap = max(float(hits.gaps[members].min()), 0.0)
            scale = min(1.0, 0.5 * self.mass(body) * gap / dt2 / total)
            points = hits.points[members].tolist()
            for pull, point in zip(self._pulls[members].tolist(), points, strict=True):
                force = (axis[0] * pull * scale, axis[1] * pull * scale, axis[2] * pull * scale)
                pb.applyExternalForce(body, -1, force, point, pb.WORLD_FRAME, self.client)
                reaction = v3.sub(reaction, force)
                moment = v3.add(moment, v3.cross(v3.sub(point, centre), v3.scale(force, -1.0)))
        for body in self.held:
            # What the part asks of the magnet (its weight, inertia and the contacts of what
            # rests on it or presses it) the magnet passes on to the disc.
            weight = (0.0, 0.0, -GRAVITY * self.mass(body))
            reaction = v3.add(reaction, self._loads.get(body, weight))
        for other, point, force in self._attractions:
            pb.applyExternalForce(other, -1, force, point, pb.WORLD_FRAME, self.client)
        return reaction, moment

    def carry(self) -> None:
        """Set every held part's pose and velocity from the disc's (before a physics step)."""
        if not self.held:
            return
        disc_pose = pb.getBasePositionAndOrientation(self.disc, physicsClientId=self.client)
        velocity, spin = pb.getBaseVelocity(self.disc, physicsClientId=self.client)
        for body, (relative, _) in self.held.items():
            position, orientation = pb.multiplyTransforms(*disc_pose, *relative)
            pb.resetBasePositionAndOrientation(body, position, orientation, self.client)
            linear = v3.add(velocity, v3.cross(spin, v3.sub(position, disc_pose[0])))
            pb.resetBaseVelocity(body, linear, spin, physicsClientId=self.client)

    def _attractions_of(self, held: int, contacts) -> list[tuple[int, list, Vector]]:
        # Flux propagation (module doc): each steel part touching `held` is pulled towards it
        # with propagation_force * flux share * current share in all, spread evenly over its
        # contact points (a manifold's point count is the solver's, not the magnet's), each
        # share along its point's normal. Returns (part, point, force) per contact point.
        share = self.flux.get(held, 0.0) * self._scale
        if share <= 0:
            return []
        touching: dict[int, list] = {}
        for contact in contacts:
            if contact[2] in self.steel and contact[2] not in self.held:
                touching.setdefault(contact[2], []).append(contact)
        attractions = []
        for other, points in touching.items():
            force = self.params.propagation_force * share / len(points)
            for contact in points:
                # contactNormalOnB points from the other body (B) towards the held one (A).
                attractions.append((other, list(contact[6]), v3.scale(contact[7], force)))
        return attractions
