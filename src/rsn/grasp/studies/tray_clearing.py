"""Clearing a whole tray, one pick at a time, under one protocol: a scrub nurse's task.

From a settled tray (:func:`rsn.grasp.sim.full_tray.settled_tray`), each attempt:

1. *Look*: the instruments still on the tray are rebuilt at their poses (static: looking moves
   nothing); the rig's camera takes an overview of the tray (``overview_resolution``), and the
   pile masks of what is left choose the next pile (:func:`rsn.grasp.sim.full_tray.next_pile`).
2. *Plan*: the depth camera's view of that pile (:func:`rsn.grasp.perception.camera.camera_view`,
the
   pile's mask as its segmentation) and :func:`rsn.grasp.perception.camera.plan_approach`, with the
   hand-eye error of the trial study. A pile whose view yields no plan (no scan line, no depth)
   is a failed attempt of cause ``no_plan``. The target is the instrument under the aim (the
   pile's member nearest it when the aim misses the pile).
3. *Pick*: a fresh world of the remaining instruments at their poses, dynamic only within
   ``dynamic_margin_mm`` of the chosen pile (the piles farther off stay where they lie, as in the
   trial scenes: the gripper and what it carries never reach them; simulating them would cost
   most of the time), the end effector parked over the pad, and
   :func:`rsn.grasp.control.protocols.pick` under `protocol`.
4. *Count*: what lies on the pad was cleared (two or more: a double pick); what left the tray
   elsewhere was dropped off it. Both are taken away; everything else keeps its pose for the
   next attempt (no body is moved between attempts).

It stops when the tray is empty, when no pile shows ``min_pixels`` pixels, or after
``attempts_per_instrument`` x 31 attempts. An attempt's failure cause is the pick's
(:data:`rsn.grasp.analysis.outcomes.FAILURES`) or ``no_plan``, for attempts that clear nothing.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np
import pybullet as pb

from rsn.grasp.control.motions import Logger
from rsn.grasp.control.protocols import Pick, controller, pick
from rsn.grasp.perception.camera import camera_view, heightmap, plan_approach
from rsn.grasp.sim.full_tray import PART, Tray, next_pile, on_tray, pile_masks, split_piles
from rsn.grasp.sim.piles import (
    PARK_READS,
    TRAY_HALF,
    Layout,
    build_world,
    near_piles,
    on_pad,
    parked_effector,
)
from rsn.grasp.sim.world import RigParams, rig_world
from rsn.seeding import rng


def clear_tray(
    tray: Tray,
    protocol: str,
    grasp: dict[str, Any],
    seed: int,
    calibration,
    gains: np.ndarray,
    sigma_ref: float,
    *,
    snapshot_every: int | None = None,
) -> tuple[list[dict[str, Any]], list[tuple[int, np.ndarray]]]:
    """Clear `tray` under `protocol` (module doc).

    Parameters
    ----------
    tray : Tray
    protocol : str
        A protocol with a controller (:data:`rsn.grasp.control.protocols.CONTROLLERS`).
    grasp : dict
        The ``grasp`` config (``tray``, ``rig``, ``camera``, ``pose``, ``noise``, ``control``,
        ``dynamic_margin_mm``).
    seed : int
    calibration : rsn.grasp.control.forces.Calibration
    gains : (4,) float
        The sensors' gains.
    sigma_ref : float
    snapshot_every : int or None, keyword-only
        Keep the overview's height image ``(H, W) float64`` before attempt 0, every
        `snapshot_every` attempts, and at the end; None keeps none.

    Returns
    -------
    attempts : list of dict
        One row per attempt (:func:`_attempt_row`).
    snapshots : list of (int, (H, W) float64)
        ``(attempts made, height image)``.
    """
    settings = grasp["tray"]
    params = RigParams.from_config(grasp["rig"])
    budget = int(round(settings["attempts_per_instrument"] * len(tray.layout.placements)))
    poses = list(tray.poses)
    left = list(range(len(poses)))
    failures: dict[int, int] = {}
    attempts: list[dict[str, Any]] = []
    snapshots: list[tuple[int, np.ndarray]] = []
    while left and len(attempts) < budget:
        attempt = len(attempts)
        view_rng = rng(seed, "grasp", "tray", "view", tray.index, attempt)
        height, pile, plan = _look(tray, left, poses, grasp, params, failures, view_rng, sigma_ref)
        if snapshot_every and attempt % snapshot_every == 0:
            snapshots.append((attempt, height))
        if pile is None:
            break
        if plan is None:
            failures[pile] = failures.get(pile, 0) + 1
            attempts.append(_attempt_row(tray, protocol, attempt, pile, None, len(left)))
            continue
        noise = rng(seed, "grasp", "tray", "sensor", tray.index, protocol, attempt)
        outcome, moved, picked, dropped = _pick(
            tray, left, poses, plan, protocol, grasp, params, calibration, gains, noise
        )
        poses = moved
        left = [i for i in left if i not in picked and i not in dropped]
        failures[pile] = 0 if picked else failures.get(pile, 0) + 1
        row = _attempt_row(tray, protocol, attempt, pile, plan[1], len(left), outcome=outcome)
        row |= {
            "picked": len(picked),
            "picked_names": ";".join(tray.layout.placements[i].name for i in picked),
            "dropped_off_tray": len(dropped),
            "failure": "" if picked else outcome["failure"],
        }
        attempts.append(row)
    if snapshot_every:
        height, *_ = _look(tray, left, poses, grasp, params, failures, None, sigma_ref)
        snapshots.append((len(attempts), height))
    return attempts, snapshots


def tray_overview(client: int, bodies: list[int], resolution: float):
    """The rig camera's view of the whole tray: height ``(H, W)`` (m), label, geometry."""
    return heightmap(
        client,
        bodies,
        centre=(0.0, 0.0),
        size=tuple(2 * h for h in TRAY_HALF),
        resolution=resolution,
    )


def _subset(layout: Layout, left: list[int], pile: int) -> Layout:
    return replace(layout, placements=[layout.placements[i] for i in left], target_pile=pile)


def _look(tray, left, poses, grasp, params, failures, view_rng, sigma_ref):
    # The overview, the next pile and (with a view stream) its plan: the approach, the target
    # and the piles within reach of it (dynamic in the pick), in a static world of what is left.
    settings = grasp["tray"]
    layout = _subset(tray.layout, left, -1)
    with rig_world(params) as (client, _):
        bodies, _ = build_world(client, layout, poses=[poses[i] for i in left], dynamic=set())
        height, label, _ = tray_overview(client, bodies, settings["overview_resolution"])
        piles: dict[int, list[int]] = {}
        for k, placement in enumerate(layout.placements):
            piles.setdefault(placement.pile, []).append(k)
        piles = split_piles(label, piles)
        masks = pile_masks(label, piles)
        pile = next_pile(height, masks, failures, min_pixels=int(settings["min_pixels"]))
        if pile is None or view_rng is None:
            return height, pile, None
        members = piles[pile]
        depth, mask, geometry = camera_view(
            client,
            bodies,
            members,
            grasp["camera"],
            view_rng,
            margin=settings["view_margin_mm"] / 1000,
        )
        try:
            approach = plan_approach(
                depth,
                mask,
                geometry,
                grasp,
                sigma_ref,
                view_rng,
                added_angle_deg=0.0,
                name=f"tray {tray.index} pile {pile}",
            )
        except ValueError:
            return height, pile, None
        under = _under(client, bodies, members, approach.aim)
        margin = grasp["dynamic_margin_mm"] / 1000
        near = near_piles(client, bodies, replace(layout, target_pile=pile // PART), margin=margin)
        moving = {left[k] for k, p in enumerate(layout.placements) if p.pile in near}
        return height, pile, (approach, left[under], moving)


def _under(client: int, bodies: list[int], members: list[int], aim: np.ndarray) -> int:
    # The pile member under the aim, else the member whose centre is nearest it.
    hit = pb.rayTest([*aim[:2], 0.2], [*aim[:2], -0.02], physicsClientId=client)[0][0]
    member_bodies = [bodies[k] for k in members]
    if hit in member_bodies:
        return members[member_bodies.index(hit)]
    centres = np.array(
        [pb.getBasePositionAndOrientation(b, physicsClientId=client)[0] for b in member_bodies]
    )
    return members[int(np.argmin(np.linalg.norm(centres[:, :2] - aim[:2], axis=1)))]


def _pick(tray, left, poses, plan, protocol, grasp, params, calibration, gains, noise):
    approach, target, moving = plan
    # Rebuilt with the moving instruments as pile 1 and the rest as pile 0 (build_world's
    # dynamic set is one of piles).
    layout = _subset(tray.layout, left, 1)
    layout = replace(
        layout,
        placements=[
            replace(p, pile=int(i in moving)) for i, p in zip(left, layout.placements, strict=True)
        ],
    )
    with rig_world(params) as (client, _):
        bodies, _ = build_world(client, layout, poses=[poses[i] for i in left], dynamic={1})
        effector = parked_effector(client, params, bodies, layout, gains, noise)
        effector.step(params.steps_per_read * PARK_READS)
        start = effector.time
        log = Logger(effector, calibration, {"protocol": protocol})
        state = Pick(
            effector, calibration, grasp, approach, client, bodies[left.index(target)], log
        )
        outcome = pick(state, controller(protocol))
        outcome["duration_s"] = effector.time - start
        on_the_pad = set(on_pad(client, bodies))
        moved = list(poses)
        picked, dropped = [], []
        for k, body in enumerate(bodies):
            pose = pb.getBasePositionAndOrientation(body, physicsClientId=client)
            moved[left[k]] = pose
            if k in on_the_pad:
                picked.append(left[k])
            elif not on_tray(pose[0]):
                dropped.append(left[k])
    return outcome, moved, picked, dropped


def _attempt_row(tray, protocol, attempt, pile, target, left, *, outcome=None) -> dict[str, Any]:
    outcome = outcome or {}
    return {
        "tray": tray.index,
        "protocol": protocol,
        "attempt": attempt,
        "pile": pile,
        "target": "" if target is None else tray.layout.placements[target].name,
        "picked": 0,
        "picked_names": "",
        "dropped_off_tray": 0,
        "failure": outcome.get("failure", "no_plan"),
        "misalignment_deg": outcome.get("misalignment_deg", np.nan),
        "contact": outcome.get("contact", False),
        "duration_s": round(float(outcome.get("duration_s", 0.0)), 6),
        "left_after": left,
    }
