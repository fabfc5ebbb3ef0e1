"""One scene of the grasping experiment, picked under each protocol from the same start (paired).

A scene (paper, "Reactive Grasping Protocol" and experiment):

1. A seeded layout (:mod:`rsn.grasp.sim.piles`; redrawn while piles interpenetrate) settles for
   ``settle_s`` with the end effector parked over the recognition pad; the world's state is
   saved, and every protocol starts from it.
2. The depth camera sees the target pile and :func:`rsn.grasp.perception.camera.plan_approach`
   gives the aim and approach frame, with the same hand-eye (and added) error for every protocol.
3. Each protocol's controller picks from that approach (:mod:`rsn.grasp.control.protocols`); a
   protocol identical to another up to the top of the lift (ARG to RG) branches from that one's
   world there.

Per trial: ``misalignment_deg``, the angle between the magnet face and the target's face at
switch-on (NaN when the face does not reach the target: no alignment to speak of), and
``failure``, the first thing that went wrong (:data:`rsn.grasp.analysis.outcomes.FAILURES`).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
import pybullet as pb

from rsn.grasp.control import forces as fz
from rsn.grasp.control.motions import Logger
from rsn.grasp.control.protocols import (
    ADAPTIVE_KEYS,
    Pick,
    approach_and_lift,
    controller,
    finish,
)
from rsn.grasp.perception.camera import Approach, camera_view, plan_approach
from rsn.grasp.sim.geometry import angle_between
from rsn.grasp.sim.piles import (
    PARK_READS,
    Layout,
    build_world,
    face_normal,
    make_layout,
    near_piles,
    on_pad,
    parked_effector,
    pile_is_standing,
    piles_overlap,
    settled_poses,
)
from rsn.grasp.sim.world import rig_world
from rsn.seeding import rng

LAYOUT_DRAWS = 20


@dataclass(frozen=True)
class SceneSpec:
    """Which scene: study, target type, scene id, its batch and the added orientation error."""

    study: str
    instrument: str
    scene: int
    batch: int
    added_angle_deg: float = 0.0

    def name(self, protocol: str) -> str:
        """Trace file stem: ``<study>_<protocol>_<instrument>_<scene:03d>[_a<angle>]``."""
        stem = f"{self.study}_{protocol}_{self.instrument}_{self.scene:03d}"
        return stem if self.study != "sensitivity" else f"{stem}_a{self.added_angle_deg:g}"


@dataclass(frozen=True)
class Settled:
    """A scene after settling: what every protocol's world is rebuilt from.

    ``poses`` per body ``(position, quaternion)``; ``dynamic`` the pile ids the gripper can
    reach (:func:`rsn.grasp.sim.piles.near_piles`); ``approach`` the optical plan; ``truth``
    the trial row's pose fields.
    """

    layout: Layout
    poses: list[tuple[tuple, tuple]]
    dynamic: set[int]
    approach: Approach
    truth: dict[str, Any]


def _degrees_between(axis: np.ndarray, normal: np.ndarray) -> float:
    return float(np.degrees(angle_between(axis, normal, unsigned_axis=True)))


def _layout(client, spec: SceneSpec, grasp, seed):
    stream = rng(seed, "grasp", "scene", spec.study, spec.instrument, spec.scene)
    for _ in range(LAYOUT_DRAWS):
        layout = make_layout(spec.instrument, stream, standing_fraction=grasp["standing_fraction"])
        bodies, _ = build_world(client, layout)
        if not piles_overlap(client, bodies, layout):
            return layout, bodies
        for body in bodies:
            pb.removeBody(body, physicsClientId=client)
    raise ValueError(f"scene {spec}: no collision-free layout in {LAYOUT_DRAWS} draws")


def run_scene(
    spec: SceneSpec,
    protocols: list[str],
    grasp: dict[str, Any],
    seed: int,
    calibration: fz.Calibration,
    gains: np.ndarray,
    sigma_ref: float,
) -> list[tuple[pd.DataFrame, dict[str, Any]]]:
    """Run scene `spec` under each of `protocols` from one settled state.

    Returns
    -------
    list of (trace, summary)
        Per protocol: the trace rows (:mod:`rsn.grasp.analysis.traces` format) and the trial's row.
    """
    with rig_world(grasp["rig"]) as (client, params):
        layout, bodies = _layout(client, spec, grasp, seed)
        for _ in range(int(round(grasp["settle_s"] / params.time_step))):
            pb.stepSimulation(physicsClientId=client)
        poses = settled_poses(client, bodies)
        dynamic = near_piles(client, bodies, layout, margin=grasp["dynamic_margin_mm"] / 1000)
        members = [i for i, p in enumerate(layout.placements) if p.pile == layout.target_pile]
        view_rng = rng(seed, "grasp", "pose-noise", spec.study, spec.instrument, spec.scene)
        depth, mask, geometry = camera_view(client, bodies, members, grasp["camera"], view_rng)
        approach = plan_approach(
            depth,
            mask,
            geometry,
            grasp,
            sigma_ref,
            view_rng,
            added_angle_deg=spec.added_angle_deg,
            name=spec.name("scene"),
        )
        target_normal = face_normal(client, bodies[layout.target])
        settled = Settled(
            layout=layout,
            poses=poses,
            dynamic=dynamic,
            approach=approach,
            truth={
                "pose": "standing" if approach.standing else "flat",
                "true_pose": "standing" if pile_is_standing(client, bodies, layout) else "flat",
                "pose_error_deg": _degrees_between(approach.rotation[:, 2], target_normal),
                "optical_error_deg": _degrees_between(approach.estimated_normal, target_normal),
            },
        )
    trials = {}
    for group in _branches(protocols):
        trials.update(
            _trials(
                spec, group, settled, grasp=grasp, seed=seed, calibration=calibration, gains=gains
            )
        )
    return [trials[protocol] for protocol in protocols]


def _branches(protocols: list[str]) -> list[list[str]]:
    # A protocol that lifts as another one in the scene runs as that one's branch.
    return [
        [protocol, *(other for other in protocols if controller(other).lifts_as == protocol)]
        for protocol in protocols
        if controller(protocol).lifts_as not in protocols
    ]


def _fields(spec: SceneSpec, protocol: str, truth: dict) -> dict[str, Any]:
    return {
        "trial": spec.name(protocol),
        "protocol": protocol,
        "instrument": spec.instrument,
        "pose": truth["pose"],
        "study": spec.study,
        "scene": spec.scene,
        "batch": spec.batch,
        "added_angle_deg": float(spec.added_angle_deg),
    }


def _trials(
    spec: SceneSpec, group: list[str], settled: Settled, *, grasp, seed, calibration, gains
) -> dict[str, tuple[pd.DataFrame, dict[str, Any]]]:
    # One world for the protocols of `group`: the first runs from the start; the others
    # branch from its state at the top of the lift (pybullet's saveState, the Python side
    # copied), so they share its approach, sensor noise and all, up to there.
    layout, truth = settled.layout, settled.truth
    results = {}
    with rig_world(grasp["rig"]) as (client, params):
        bodies, _ = build_world(client, layout, poses=settled.poses, dynamic=settled.dynamic)
        first, target = group[0], bodies[layout.target]
        noise = rng(seed, "grasp", "sensor-noise", spec.study, first, spec.instrument, spec.scene)
        effector = parked_effector(client, params, bodies, layout, gains, noise)
        effector.step(params.steps_per_read * PARK_READS)
        start_time = effector.time
        log = Logger(effector, calibration, _fields(spec, first, truth))
        state = Pick(effector, calibration, grasp, settled.approach, client, target, log)
        lifted = approach_and_lift(state, controller(first))
        branch = None
        if len(group) > 1:
            branch = pb.saveState(physicsClientId=client), copy.deepcopy((effector, log))
        for protocol in group:
            if protocol != first:
                pb.restoreState(branch[0], physicsClientId=client)
                effector, log = copy.deepcopy(branch[1])
                log.relabel(_fields(spec, protocol, truth))
                state = Pick(effector, calibration, grasp, settled.approach, client, target, log)
            outcome = finish(state, controller(protocol), lifted)
            picked = [layout.placements[i].name for i in on_pad(client, bodies)]
            results[protocol] = _record(
                log, truth, outcome, picked, round(effector.time - start_time, 6)
            )
    return results


def _record(log, truth, outcome, picked, duration):
    per_trial = {
        "misalignment_deg": outcome["misalignment_deg"],
        "failure": "" if picked else outcome["failure"],
        "n_picked": len(picked),
    }
    trace = pd.DataFrame(log.rows)
    for key, value in per_trial.items():
        trace[key] = value
    summary = {
        **log.fields,
        **truth,
        **per_trial,
        "picked": ";".join(picked),
        "corrections": outcome["corrections"],
        "press_load_n": outcome["press_load_n"],
        "contact": outcome["contact"],
        "duration_s": duration,
        **{key: outcome[key] for key in ADAPTIVE_KEYS},
    }
    return trace, summary
