"""The mayo tray and its piles of instruments: a seeded layout, built in a pybullet world.

World frame: ``z`` up, the tray's top surface at ``z = 0``, the robot in front of the tray
(``-y``), the recognition pad to its right (``+x``). The 31 instruments of
:func:`rsn.grasp.sim.instruments.mayo_set` are laid out in six piles on a 2 x 3 grid over the tray
(the tray is a 480 x 340 mm mayo tray, draped, so the tray friction is that of a towel):

* a *flat* pile is a row of roughly parallel instruments lying on their faces, each placed on
  top of the previous one with a random overlap of its width, so the later ones rest tilted on
  their neighbours (an overlapping pack, as in the dataset's images);
* a *standing* group is a row of instruments on their edges leaning back against each other
  and the tray's back wall (instruments "vertically packed within a group", paper, "Pose
  Estimation"). Standing groups sit in the back row, next to the wall.

Layouts whose piles interpenetrate at spawn are redrawn (:func:`piles_overlap`); what is
left settles, every pile dynamic, without anything being moved out of the way. The *target*
pile of a trial holds the trial's instrument type as its front-most member (the ``-y`` side,
nearest the robot, where the pose estimate's grasp point lands), on top of the pack. The
pile's class (flat or standing) is drawn per trial. The piles are dropped from a few
millimetres and settled by the simulation; what settles is the truth.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pybullet as pb

from rsn.grasp.sim.end_effector import EndEffector
from rsn.grasp.sim.geometry import VERTICAL, matrix
from rsn.grasp.sim.instruments import SHAPES, TYPES, mayo_set
from rsn.grasp.sim.world import RigParams

TRAY_HALF = (0.240, 0.170)  # m, half extents of the tray's top surface
WALL_HEIGHT = 0.020
PAD_CENTRE = (0.400, 0.0)  # recognition pad, right of the tray
PAD_HALF = (0.100, 0.120)
SLOT_X = (-0.120, 0.120)
SLOT_Y = (0.105, 0.0, -0.105)  # back, middle, front row
FRICTION = {"tray": 0.8, "instrument": 0.45}
PARK = np.array([PAD_CENTRE[0], PAD_CENTRE[1], 0.15])  # the end effector waits over the pad
PARK_READS = 6  # guard reads the disc settles on its springs at PARK before a pick


@dataclass(frozen=True)
class Placement:
    """One instrument's spawn pose: type, position (m), orientation quaternion (x, y, z, w)."""

    name: str
    position: tuple[float, float, float]
    orientation: tuple[float, float, float, float]
    pile: int


@dataclass
class Layout:
    """A seeded arrangement of the 31 instruments.

    Attributes
    ----------
    placements : list of Placement
    target : int
        Index into `placements` of the trial's target instrument.
    target_pile : int
        Pile id of the target (piles are numbered from 0).
    standing : bool
        Whether the target pile is a standing group.
    """

    placements: list[Placement]
    target: int
    target_pile: int
    standing: bool


def _quat(roll: float, pitch: float, yaw: float) -> tuple[float, float, float, float]:
    return tuple(pb.getQuaternionFromEuler([roll, pitch, yaw]))


def _flat_pile(
    names: list[str], centre: tuple[float, float], pile: int, rng: np.random.Generator
) -> list[Placement]:
    # Stacked from the back (+y) to the front, each member overlapping the previous one.
    yaw0 = rng.uniform(-0.12, 0.12)
    across = np.array([-np.sin(yaw0), np.cos(yaw0)])
    along = np.array([np.cos(yaw0), np.sin(yaw0)])
    widths = [SHAPES[n].width for n in names]
    offsets = [0.0]
    for previous, current in zip(widths[:-1], widths[1:], strict=True):
        overlap = rng.uniform(0.15, 0.45)
        offsets.append(offsets[-1] - (previous + current) / 2 * (1 - overlap))
    offsets = np.array(offsets) - np.mean(offsets)
    # Keep the whole pack on the tray: shift it forward or back if it overhangs a wall.
    half_extent = (np.ptp(offsets) + max(widths)) / 2
    limit = TRAY_HALF[1] - 0.005 - half_extent
    centre = (centre[0], float(np.clip(centre[1], -limit, limit)))
    placements, height = [], 0.0
    for name, offset in zip(names, offsets, strict=True):
        shift = rng.uniform(-0.015, 0.015)
        xy = np.array(centre) + offset * across + shift * along
        height += SHAPES[name].thickness + 0.001
        flip = np.pi * rng.integers(2)
        yaw = yaw0 + rng.uniform(-0.12, 0.12) + flip
        placements.append(Placement(name, (*xy, height), _quat(0.0, 0.0, yaw), pile))
    return placements


def _standing_group(
    names: list[str], centre_x: float, pile: int, rng: np.random.Generator
) -> list[Placement]:
    # On their edges, parallel, leaning back by `lean` from the vertical; the back-most member's
    # top rests on the tray wall. Each member's plane is one thickness (plus a gap) in front of
    # the previous one along the common face normal n = (0, -cos lean, sin lean).
    lean = rng.uniform(np.radians(8), np.radians(22))
    yaw = rng.uniform(-0.08, 0.08)
    cos_l, sin_l = np.cos(lean), np.sin(lean)
    placements, plane = [], None
    previous_thickness = 0.0
    for name in names:
        shape = SHAPES[name]
        z = shape.width / 2 * cos_l + shape.thickness / 2 * sin_l + 0.0003
        if plane is None:
            y = TRAY_HALF[1] - shape.width / 2 * sin_l - shape.thickness / 2 * cos_l - 0.001
            plane = -cos_l * y + sin_l * z
        else:
            plane += (previous_thickness + shape.thickness) / 2 + 0.0002
            y = (sin_l * z - plane) / cos_l
        previous_thickness = shape.thickness
        x = centre_x + rng.uniform(-0.012, 0.012)
        # Rolled so the instrument's +y points up-and-back and its face normal forward-up.
        placements.append(Placement(name, (x, y, z), _quat(np.pi / 2 - lean, 0.0, yaw), pile))
    return placements


def make_layout(target_type: str, rng: np.random.Generator, *, standing_fraction: float) -> Layout:
    """Draw a layout whose target pile has `target_type` in front, flat or standing.

    Parameters
    ----------
    target_type : str
        One of :data:`rsn.grasp.sim.instruments.TYPES`.
    rng : numpy.random.Generator
        The scene's stream (a trial's is ``rng(seed, "grasp", "scene", type, index)``).
    standing_fraction : float, keyword-only
        Probability that the target pile is a standing group.
    """
    if target_type not in TYPES:
        raise ValueError(f"unknown instrument type {target_type!r}; expected one of {TYPES}")
    standing = bool(rng.random() < standing_fraction)
    pool = mayo_set()
    pool.remove(target_type)
    rng.shuffle(pool)
    slots = [(x, row) for row in range(3) for x in SLOT_X]
    # A standing group leans on the back wall (row 0); a flat target pile lies in the front row.
    target_slot = rng.integers(2) + (0 if standing else 4)
    companions = int(rng.integers(2, 5))
    sizes = rng.multinomial(len(pool) - companions - 5, np.full(5, 0.2)) + 1
    sizes = np.insert(sizes, target_slot, companions)
    placements: list[Placement] = []
    target_index = -1
    start = 0
    for pile, ((x, row), size) in enumerate(zip(slots, sizes, strict=True)):
        names = pool[start : start + size]
        start += size
        is_target = pile == target_slot
        if is_target:
            names = [*names, target_type]  # the front-most member, placed last, on top
            kind = "standing" if standing else "flat"
        else:
            kind = "standing" if row == 0 and rng.random() < 0.5 else "flat"
        if kind == "standing":
            members = _standing_group(names, x, pile, rng)
        else:
            members = _flat_pile(names, (x, SLOT_Y[row]), pile, rng)
        if is_target:
            target_index = len(placements) + len(members) - 1
        placements.extend(members)
    return Layout(placements, target_index, int(target_slot), standing)


def build_world(
    client: int, layout: Layout, *, poses=None, dynamic: set[int] | None = None
) -> tuple[list[int], dict[str, int]]:
    """Create the tray, pad and the instruments of `layout` in pybullet `client`.

    Every instrument is a steel body. To settle, all are dynamic at their spawn poses. A
    trial's world is rebuilt from the settled `poses` with only the piles in `dynamic`
    dynamic: a pile the gripper and what it carries cannot reach stays where it settled, and
    simulating it would cost most of a trial's time. Rebuilding (rather than restoring a saved
    state) gives every protocol the same start, step for step.

    Returns
    -------
    bodies : list of int
        The instruments' body ids, in `layout.placements` order.
    fixtures : dict of str to int
        ``{"tray": id, "pad": id}``.
    """
    tray = _static_boxes(
        client,
        [
            ((0, 0, -0.005), (*TRAY_HALF, 0.005)),
            ((0, TRAY_HALF[1] + 0.0025, WALL_HEIGHT / 2), (TRAY_HALF[0], 0.0025, WALL_HEIGHT / 2)),
            ((0, -TRAY_HALF[1] - 0.0025, WALL_HEIGHT / 2), (TRAY_HALF[0], 0.0025, WALL_HEIGHT / 2)),
            ((-TRAY_HALF[0] - 0.0025, 0, WALL_HEIGHT / 2), (0.0025, TRAY_HALF[1], WALL_HEIGHT / 2)),
            ((TRAY_HALF[0] + 0.0025, 0, WALL_HEIGHT / 2), (0.0025, TRAY_HALF[1], WALL_HEIGHT / 2)),
        ],
    )
    pad = _static_boxes(client, [((*PAD_CENTRE, -0.005), (*PAD_HALF, 0.005))])
    for fixture in (tray, pad):
        pb.changeDynamics(fixture, -1, lateralFriction=FRICTION["tray"], physicsClientId=client)
    shapes = {name: instrument_shape(client, name) for name in TYPES}
    bodies = []
    for index, placement in enumerate(layout.placements):
        moving = dynamic is None or placement.pile in dynamic
        position, orientation = (
            (placement.position, placement.orientation) if poses is None else poses[index]
        )
        body = pb.createMultiBody(
            SHAPES[placement.name].mass if moving else 0.0,
            shapes[placement.name],
            basePosition=position,
            baseOrientation=orientation,
            physicsClientId=client,
        )
        pb.changeDynamics(
            body,
            -1,
            lateralFriction=FRICTION["instrument"],
            rollingFriction=0.0,
            linearDamping=0.05,
            angularDamping=0.05,
            physicsClientId=client,
        )
        bodies.append(body)
    return bodies, {"tray": tray, "pad": pad}


def parked_effector(
    client: int,
    params: RigParams,
    bodies: list[int],
    layout: Layout,
    gains: np.ndarray,
    noise: np.random.Generator,
) -> EndEffector:
    """The end effector face down at :data:`PARK`, over the built `layout` (`bodies`).

    Every instrument is steel of its type's thickness (the magnet's circuit); `gains` ``(4,)``
    are the sensors' fixed gains and `noise` their random stream.
    """
    steel = {b: SHAPES[p.name].thickness for b, p in zip(bodies, layout.placements, strict=True)}
    return EndEffector(client, params, steel, gains, noise, PARK, VERTICAL)


def piles_overlap(client: int, bodies: list[int], layout: Layout) -> bool:
    """Whether any two instruments of different piles interpenetrate at their spawn poses."""
    for i, body in enumerate(bodies):
        for j in range(i + 1, len(bodies)):
            if layout.placements[i].pile == layout.placements[j].pile:
                continue
            if pb.getClosestPoints(body, bodies[j], 0.0, physicsClientId=client):
                return True
    return False


def _static_boxes(client: int, boxes: list[tuple[tuple, tuple]]) -> int:
    shape = pb.createCollisionShapeArray(
        [pb.GEOM_BOX] * len(boxes),
        halfExtents=[list(half) for _, half in boxes],
        collisionFramePositions=[list(pos) for pos, _ in boxes],
        physicsClientId=client,
    )
    return pb.createMultiBody(0, shape, physicsClientId=client)


def instrument_shape(client: int, name: str) -> int:
    """The collision shape of instrument type `name` (a compound of boxes) in `client`."""
    shape = SHAPES[name]
    return pb.createCollisionShapeArray(
        [pb.GEOM_BOX] * len(shape.boxes),
        halfExtents=[[lx / 2, ly / 2, shape.thickness / 2] for _, _, lx, ly in shape.boxes],
        collisionFramePositions=[[x, y, 0.0] for x, y, _, _ in shape.boxes],
        physicsClientId=client,
    )


def on_pad(client: int, bodies: list[int]) -> list[int]:
    """The indices of `bodies` whose centre lies over the recognition pad."""
    held = []
    for index, body in enumerate(bodies):
        (x, y, z), _ = pb.getBasePositionAndOrientation(body, physicsClientId=client)
        if (
            abs(x - PAD_CENTRE[0]) < PAD_HALF[0]
            and abs(y - PAD_CENTRE[1]) < PAD_HALF[1]
            and z > -0.01
        ):
            held.append(index)
    return held


def pile_is_standing(client: int, bodies: list[int], layout: Layout) -> bool:
    """The target pile's truth: its members' face normals lean more than 45 degrees on average."""
    members = [
        b for b, p in zip(bodies, layout.placements, strict=True) if p.pile == layout.target_pile
    ]
    return float(np.mean([face_tilt(client, body) for body in members])) > np.pi / 4


def face_normal(client: int, body: int) -> np.ndarray:
    """A body's face normal ``(3,)``: its local ``z`` in the world frame."""
    return matrix(pb.getBasePositionAndOrientation(body, physicsClientId=client)[1])[:, 2]


def face_tilt(client: int, body: int) -> float:
    """Angle in radians between a body's face normal (its local ``z``) and the vertical."""
    _, orientation = pb.getBasePositionAndOrientation(body, physicsClientId=client)
    normal = np.array(pb.getMatrixFromQuaternion(orientation)).reshape(3, 3)[:, 2]
    return float(np.arccos(min(1.0, abs(normal[2]))))


def near_piles(client: int, bodies: list[int], layout: Layout, *, margin: float) -> set[int]:
    """Pile ids whose bounding box comes within `margin` (m) of the target pile's (in x, y)."""
    boxes: dict[int, list] = {}
    for body, placement in zip(bodies, layout.placements, strict=True):
        boxes.setdefault(placement.pile, []).append(pb.getAABB(body, physicsClientId=client))
    target = np.array(boxes[layout.target_pile])
    low, high = target[:, 0].min(axis=0) - margin, target[:, 1].max(axis=0) + margin
    near = set()
    for pile, pile_boxes in boxes.items():
        box = np.array(pile_boxes)
        if np.all(box[:, 0].min(axis=0)[:2] <= high[:2]) and np.all(
            box[:, 1].max(axis=0)[:2] >= low[:2]
        ):
            near.add(pile)
    return near


def settled_poses(client: int, bodies: list[int]) -> list[tuple[tuple, tuple]]:
    """Every body's ``(position, orientation)`` now."""
    return [pb.getBasePositionAndOrientation(b, physicsClientId=client) for b in bodies]
