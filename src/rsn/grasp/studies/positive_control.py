"""The positive control: one instrument flat on the bare tray, approached some degrees off.

A scene whose approach is deliberately tilted from the instrument's face by `tilt_deg` (about
its long axis, or across it), everything else ideal: RG's force loop must end aligned and
pick it. OLG's outcome on the same scene shows what the misalignment costs without the loop.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

import numpy as np
import pybullet as pb

from rsn.grasp.control.motions import Logger
from rsn.grasp.control.protocols import Pick, controller, pick
from rsn.grasp.perception.camera import Approach
from rsn.grasp.sim.geometry import VERTICAL, axis_angle
from rsn.grasp.sim.instruments import SHAPES
from rsn.grasp.sim.piles import Layout, Placement, build_world, on_pad, parked_effector
from rsn.grasp.sim.world import rig_world
from rsn.seeding import rng

SETTLE_STEPS = 40  # the bench piles come to rest on the bare tray


def control_trial(
    protocol: str, name: str, grasp: dict, calibration, gains, *, tilt_deg: float, about: str
) -> dict:
    """Pick instrument type `name` lying flat at the tray's centre under `protocol`.

    The approach is vertical turned by `tilt_deg` about the instrument's long axis
    (``about="long"``) or across it (``"across"``), aimed at the middle of its longest box.

    Returns
    -------
    dict
        ``misalignment_deg``, ``failure``, ``n_picked``
        (:func:`rsn.grasp.control.protocols.pick`).
    """
    shape = SHAPES[name]
    layout = Layout(
        [Placement(name, (0.0, 0.0, shape.thickness / 2 + 0.0002), (0, 0, 0, 1), 0)], 0, 0, False
    )
    x, y, _, _ = max(shape.boxes, key=lambda box: box[2])
    axis = np.array([1.0, 0.0, 0.0]) if about == "long" else np.array([0.0, 1.0, 0.0])
    approach = top_down_approach(
        np.array([x, y, shape.thickness]), VERTICAL @ axis_angle(axis, np.radians(tilt_deg))
    )
    noise = rng(0, "grasp", "control", protocol)
    with bench_world(layout, grasp, gains, noise) as (client, bodies, effector):
        log = Logger(effector, calibration, {"protocol": protocol})
        state = Pick(effector, calibration, grasp, approach, client, bodies[0], log)
        outcome = pick(state, controller(protocol))
        picked = len(on_pad(client, bodies))
    failure = "" if picked else outcome["failure"]
    return {**outcome, "failure": failure, "n_picked": picked}


def top_down_approach(aim: np.ndarray, rotation: np.ndarray = VERTICAL) -> Approach:
    """A bench's known approach: aim `aim` (3,) and frame `rotation` (3, 3), a flat pile."""
    return Approach(
        aim=aim,
        rotation=rotation,
        pose=None,
        standing=False,
        estimated_normal=np.array([0.0, 0.0, 1.0]),
    )


@contextmanager
def bench_world(layout: Layout, grasp: dict, gains, noise) -> Iterator[tuple]:
    """A bench scene: `layout` on the bare tray, settled, the end effector parked over the pad.

    Yields ``(client, bodies, effector)``; the world is disconnected on exit. Every placement
    is steel (its instrument's thickness); `noise` is the sensors' random stream.
    """
    with rig_world(grasp["rig"]) as (client, params):
        bodies, _ = build_world(client, layout)
        for _ in range(SETTLE_STEPS):
            pb.stepSimulation(physicsClientId=client)
        yield client, bodies, parked_effector(client, params, bodies, layout, gains, noise)
