"""The adaptive controller's bench: known loads under the magnet, RG against ARG.

Each case lays a target flat at the tray's centre and, optionally, a neighbour flat beside it
(its near edge `offset_mm` from the target's axis, so that it lies partly under the magnet's
20 mm face), aims the approach straight down at the target's longest box and picks under RG
and under ARG from the same start. The bench, unlike the robot, reads the simulator's truth:
what hangs from the magnet at the top of the lift (what it holds and what touches only that)
and its mass.

* Positive control: a neighbour under the face's edge is lifted with the target (RG's false
  alarm); ARG must end with one instrument on the pad.
* Sensing error: ARG's first held-load reading (:func:`rsn.grasp.control.adaptive.held_load`, face
  down at the top of the lift) against the true mass hanging then (what the face holds and
  what rests on it or is drawn to it by flux propagation, touching nothing else), over the
  cases' loads. A case where a part is carried only in part (a scalpel hooked on the target
  at one end, its other end still on the tray) has no single true load: it is counted
  (``partly_carried``) and left out of the sensing error.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
import pybullet as pb

from rsn.grasp.control.motions import Logger
from rsn.grasp.control.protocols import ADAPTIVE_KEYS, Pick, approach_and_lift, controller, finish
from rsn.grasp.sim.instruments import SHAPES
from rsn.grasp.sim.piles import Layout, Placement, on_pad
from rsn.grasp.studies.positive_control import bench_world, top_down_approach
from rsn.seeding import rng


@dataclass(frozen=True)
class BenchCase:
    """A target type and an optional neighbour beside it (its near edge off the axis, mm)."""

    target: str
    neighbour: str | None = None
    offset_mm: float = 6.0

    @property
    def name(self) -> str:
        """``target`` or ``target+neighbour@offset``."""
        if self.neighbour is None:
            return self.target
        return f"{self.target}+{self.neighbour}@{self.offset_mm:g}"


CASES: tuple[BenchCase, ...] = (
    *(BenchCase(name) for name in SHAPES),
    BenchCase("scalpel", "scalpel", 6.0),
    BenchCase("scalpel", "scalpel", 7.0),
    BenchCase("hemostat", "scalpel", 6.0),
    BenchCase("babcock", "scalpel", 6.0),
    BenchCase("scissors", "scalpel", 8.0),
    BenchCase("retractor", "scalpel", 8.0),
)


def bench_trial(case: BenchCase, protocol: str, grasp: dict, calibration, gains) -> dict:
    """Pick `case` under `protocol`; the truth at the top of the lift and the outcome.

    Returns
    -------
    dict
        ``case, protocol, true_held_g, true_held_count, partly_carried, n_picked`` and the
        adaptive keys of :func:`rsn.grasp.control.protocols.pick` (``sensed_g`` etc.; None under
        RG).
    """
    target = SHAPES[case.target]
    x, y, _, width = max(target.boxes, key=lambda box: box[2])
    placements = [
        Placement(case.target, (0.0, 0.0, target.thickness / 2 + 0.0002), (0, 0, 0, 1), 0)
    ]
    if case.neighbour is not None:
        other = SHAPES[case.neighbour]
        across = case.offset_mm / 1000 + other.width / 2
        z = other.thickness / 2 + 0.0002
        placements.append(Placement(case.neighbour, (x, y + across, z), (0, 0, 0, 1), 0))
    layout = Layout(placements, 0, 0, False)
    approach = top_down_approach(np.array([x, y, target.thickness]))
    noise = rng(0, "grasp", "adaptive-bench", case.name)
    with bench_world(layout, grasp, gains, noise) as (client, bodies, effector):
        log = Logger(effector, calibration, {"protocol": protocol, "instrument": case.target})
        state = Pick(effector, calibration, grasp, approach, client, bodies[0], log)
        lifted = approach_and_lift(state, controller(protocol))
        held, partly = _carried(client, bodies, effector)
        truth = 1000 * sum(effector.magnet.mass(body) for body in held)
        outcome = finish(state, controller(protocol), lifted)
        picked = len(on_pad(client, bodies))
    return {
        "case": case.name,
        "protocol": protocol,
        "true_held_g": truth,
        "true_held_count": len(held),
        "partly_carried": len(partly),
        "n_picked": picked,
        **{k: outcome[k] for k in ADAPTIVE_KEYS},
    }


def _carried(client: int, bodies: list[int], effector) -> tuple[list[int], list[int]]:
    # The bodies whose whole weight hangs from the magnet (held, or touching only what is
    # held and the disc), and those touching a held one and something else as well.
    held = set(effector.magnet.held)
    whole, partly = [b for b in bodies if b in held], []
    for body in bodies:
        touching = {c[2] for c in pb.getContactPoints(bodyA=body, physicsClientId=client)}
        if body not in held and touching & held:
            (whole if touching <= held | {effector.body} else partly).append(body)
    return whole, partly


def adaptive_bench(grasp: dict, calibration, gains, cases=CASES) -> pd.DataFrame:
    """Every case under RG and ARG: one row each (:func:`bench_trial`), plus ``error_g``
    (ARG's sensed minus true held mass; NaN where a part is carried only in part)."""
    rows = pd.DataFrame(
        [
            bench_trial(case, protocol, grasp, calibration, gains)
            for case in cases
            for protocol in ("rg", "arg")
        ]
    )
    rows["error_g"] = (rows["sensed_g"].astype(float) - rows["true_held_g"]).where(
        rows["partly_carried"] == 0
    )
    return rows
