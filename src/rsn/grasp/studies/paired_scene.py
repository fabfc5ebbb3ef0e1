"""One scene of the grasping experiment, picked under each protocol from the same start (paired).

A scene (paper, "Reactive Grasping Protocol" and experiment):

1. A seeded layout (:mod:`rsn.grasp.sim.piles`; redrawn while piles interpenetrate) settles for
   ``settle_s`` with the end effector parked over the recognition pad; the world's state is
   saved, and every protocol starts from it.
2. The depth camera sees the target pile and :func:`rsn.grasp.perception.camera.plan_approach` gives
the
   aim and approach frame, with the same hand-eye (and added) error for every protocol.
3. ``move`` to ``standoff_mm`` off the aim along the axis. RG runs the reactive loop
   (:mod:`rsn.grasp.control.motions`: guarded approach, press, orientation servo) and grasps at its
   final contact. OLG under ``control.olg_approach: guarded`` runs the same approach and press
   without the servo ("the RG protocol additionally used force sensors to correct the
   orientation", paper, experiment), so both press alike; under ``drive`` it travels
   ``press_mm`` past the estimated surface at ``approach_mm_s`` and grasps (the press then
   bounded only by the arm's force limit, :mod:`rsn.grasp.sim.end_effector`).
4. ``grasp`` (magnet on), ``lift``, ``transfer`` above the pad, ``release`` (magnet off): the
   instruments on the pad are the outcome (success: at least one; false alarm: more).

Per trial: ``misalignment_deg``, the angle between the magnet face and the target's face at
switch-on (NaN when the face does not reach the target: no alignment to speak of), and
``failure``, the first thing that went wrong (:data:`FAILURES`).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
import pybullet as pb

from rsn.grasp.control import forces as fz
from rsn.grasp.control.adaptive import AdaptiveParams, shed
from rsn.grasp.control.motions import (
    Gains,
    Logger,
    guarded_approach,
    hold,
    press,
    servo_flush,
    travel,
)
from rsn.grasp.control.sensor_calibration import VERTICAL
from rsn.grasp.perception.camera import camera_view, plan_approach
from rsn.grasp.sim.end_effector import EndEffector
from rsn.grasp.sim.geometry import angle_between, matrix
from rsn.grasp.sim.instruments import SHAPES
from rsn.grasp.sim.piles import (
    PAD_CENTRE,
    build_world,
    make_layout,
    near_piles,
    on_pad,
    pile_is_standing,
    piles_overlap,
    settled_poses,
)
from rsn.grasp.sim.world import RigParams, new_world
from rsn.seeding import rng

PARK = np.array([PAD_CENTRE[0], PAD_CENTRE[1], 0.15])
FAILURES = ("no_contact", "weak_hold", "lost_in_lift", "lost_in_transfer", "knocked_off")
KNOCKED_MM = 8.0  # the target moved this far before switch-on: knocked
LAYOUT_DRAWS = 20
ADAPTIVE_KEYS = ("sensed_g", "held_g", "one_g", "n_sheds", "current", "regrasps")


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
    params = RigParams.from_config(grasp["rig"])
    client = new_world(params)
    try:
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
        target_normal = _face_normal(client, bodies[layout.target])
        truth = {
            "pose": "standing" if approach.standing else "flat",
            "true_pose": "standing" if pile_is_standing(client, bodies, layout) else "flat",
            "pose_error_deg": float(
                np.degrees(
                    angle_between(approach.rotation[:, 2], target_normal, unsigned_axis=True)
                )
            ),
            "optical_error_deg": float(
                np.degrees(
                    angle_between(approach.estimated_normal, target_normal, unsigned_axis=True)
                )
            ),
        }
    finally:
        pb.disconnect(client)
    trials = {}
    for group in _branches(protocols):
        trials.update(
            _trials(
                spec,
                group,
                grasp,
                seed,
                calibration,
                gains,
                layout,
                poses,
                dynamic,
                approach,
                truth,
            )
        )
    return [trials[protocol] for protocol in protocols]


def _branches(protocols: list[str]) -> list[list[str]]:
    # arg is RG up to the top of the lift: with both, it branches from RG's run there.
    shared = "rg" in protocols and "arg" in protocols
    return [
        ["rg", "arg"] if shared and protocol == "rg" else [protocol]
        for protocol in protocols
        if not (shared and protocol == "arg")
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
    spec, group, grasp, seed, calibration, gains, layout, poses, dynamic, approach, truth
) -> dict[str, tuple[pd.DataFrame, dict[str, Any]]]:
    # One world for the protocols of `group`: the first runs from the start; the others
    # branch from its state at the top of the lift (pybullet's saveState, the Python side
    # copied), so they share its approach, sensor noise and all, up to there.
    params = RigParams.from_config(grasp["rig"])
    client = new_world(params)
    results = {}
    try:
        bodies, _ = build_world(client, layout, poses=poses, dynamic=dynamic)
        steel = {
            b: SHAPES[p.name].thickness for b, p in zip(bodies, layout.placements, strict=True)
        }
        first, target = group[0], bodies[layout.target]
        noise = rng(seed, "grasp", "sensor-noise", spec.study, first, spec.instrument, spec.scene)
        effector = EndEffector(client, params, steel, gains, noise, PARK, VERTICAL)
        effector.step(params.steps_per_read * 6)
        start_time = effector.time
        log = Logger(effector, calibration, _fields(spec, first, truth))
        lifted = approach_and_lift(
            effector, first, calibration, grasp, approach, client, target, log
        )
        branch = None
        if len(group) > 1:
            branch = pb.saveState(physicsClientId=client), copy.deepcopy((effector, log))
        for protocol in group:
            if protocol != first:
                pb.restoreState(branch[0], physicsClientId=client)
                effector, log = copy.deepcopy(branch[1])
                log.relabel(_fields(spec, protocol, truth))
            outcome = finish(
                effector, protocol, calibration, grasp, approach, client, target, log, lifted
            )
            picked = [layout.placements[i].name for i in on_pad(client, bodies)]
            results[protocol] = _record(
                log, truth, outcome, picked, round(effector.time - start_time, 6)
            )
    finally:
        pb.disconnect(client)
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


def _adaptive(effector, calibration, grasp, approach, client, target, log, lifted):
    # ARG from the top of the lift (rsn.grasp.control.adaptive): shed; while nothing hangs (an empty
    # lift, or all shed) go back down under RG's approach, at most `regrasps` times. The keys:
    # the first reading, the last load, all sheds, the lowest current; and the last lift.
    settings = AdaptiveParams.from_config(grasp["adaptive"])
    instrument = log.fields.get("instrument")
    report = shed(effector, log, calibration, settings, instrument=instrument)
    first, sheds, lowest, regrasps = report["sensed_g"], report["n_sheds"], report["current"], 0
    while report["held_g"] < settings.margin_g and regrasps < settings.regrasps:
        regrasps += 1
        effector.magnet_on = False
        lifted = approach_and_lift(
            effector, "rg", calibration, grasp, approach, client, target, log
        )
        report = shed(effector, log, calibration, settings, instrument=instrument)
        sheds, lowest = sheds + report["n_sheds"], min(lowest, report["current"])
    report |= {"sensed_g": first, "n_sheds": sheds, "current": lowest, "regrasps": regrasps}
    return {key: report[key] for key in ADAPTIVE_KEYS}, lifted


def _face_normal(client: int, body: int) -> np.ndarray:
    return matrix(pb.getBasePositionAndOrientation(body, physicsClientId=client)[1])[:, 2]


def _held(client: int, effector: EndEffector, body: int) -> bool:
    return body in effector.magnet.held


def pick(effector, protocol, calibration, grasp, approach, client, target, log=None) -> dict:
    """Run one pick under `protocol` from the approach; the outcome at each stage.

    Returns ``misalignment_deg`` (face to the target's face at switch-on), ``failure`` (the
    first stage that failed, :data:`FAILURES`, for a trial that picks nothing),
    ``corrections``, ``contact``, ``press_load_n`` and the adaptive controller's
    :data:`ADAPTIVE_KEYS` (None, and ``n_sheds`` 0, ``current`` 1 and ``regrasps`` 0, under
    olg and rg; after an arg regrasp the outcome is the regrasp's). Under ``arg`` the target's
    type is ``log.fields["instrument"]`` when the log has one (:mod:`rsn.grasp.control.adaptive`).
    """
    log = Logger(effector, calibration, {"protocol": protocol}) if log is None else log
    lifted = approach_and_lift(
        effector, protocol, calibration, grasp, approach, client, target, log
    )
    return finish(effector, protocol, calibration, grasp, approach, client, target, log, lifted)


def approach_and_lift(effector, protocol, calibration, grasp, approach, client, target, log):
    """Steps 3-4 up to the top of the lift (module doc): approach, switch on, lift.

    Returns what :func:`finish` needs: ``misalignment_deg``, ``corrections``, ``contact``,
    ``press_load_n`` (the largest guard read's summed axial load from the approach to the end
    of the grasp, N), ``under``, ``moved``, ``held_early``, ``held_top`` and ``lift`` (the
    wrist's top, (3,)).
    """
    control = grasp["control"]
    gains = Gains.from_config(control)
    rotation, aim = approach.rotation, approach.aim
    standoff = control["standoff_mm"] / 1000
    start = aim + rotation[:, 2] * standoff
    before = np.asarray(pb.getBasePositionAndOrientation(target, physicsClientId=client)[0])
    travel(
        effector, log, "move", np.array([*start[:2], start[2] + 0.05]), rotation, control["move_s"]
    )
    travel(effector, log, "move", start, rotation, control["move_s"] / 2)
    effector.peak_load = 0.0  # the press's load, from the approach to the end of the grasp
    corrections, contact = 0, True
    if protocol == "olg" and control["olg_approach"] == "drive":
        depth = standoff + control["press_mm"] / 1000
        travel(
            effector,
            log,
            "approach",
            aim - rotation[:, 2] * control["press_mm"] / 1000,
            rotation,
            depth / (control["approach_mm_s"] / 1000),
        )
    else:
        tare = guarded_approach(
            effector,
            log,
            calibration,
            gains,
            aim,
            rotation,
            standoff=standoff,
            overtravel=control["overtravel_mm"] / 1000,
        )
        contact = tare is not None
        if contact:
            press(effector, log, calibration, gains, tare=tare, limit=0.004)
            if protocol != "olg":  # a guarded OLG: RG's approach and press, no correction
                corrections = servo_flush(effector, log, calibration, gains, tare=tare)
    face, disc = effector.actual_face()
    faced = effector.face_contact()
    under = bool(np.any((faced.bodies == target) & (faced.gaps < effector.params.magnet.reach)))
    # Only where the face touches the target is there an alignment to speak of.
    misalignment = (
        float(
            np.degrees(angle_between(disc[:, 2], _face_normal(client, target), unsigned_axis=True))
        )
        if under
        else float("nan")
    )
    moved = np.linalg.norm(
        np.asarray(pb.getBasePositionAndOrientation(target, physicsClientId=client)[0])[:2]
        - before[:2]
    )
    effector.magnet_on = True
    hold(effector, log, "grasp", 0.2)
    press_load = effector.peak_load
    effector.rebase()
    lift = effector.position + np.array([0.0, 0.0, control["lift_mm"] / 1000])
    # Back out along the face axis first (out of a standing group), then up.
    early = effector.position + effector.rotation[:, 2] * 0.015
    travel(effector, log, "lift", early, effector.rotation.copy(), control["lift_s"] / 2)
    held_early = _held(client, effector, target)
    travel(effector, log, "lift", lift, effector.rotation.copy(), control["lift_s"])
    held_top = _held(client, effector, target)
    return {
        "misalignment_deg": misalignment,
        "corrections": corrections,
        "contact": contact,
        "press_load_n": press_load,
        "under": under,
        "moved": moved,
        "held_early": held_early,
        "held_top": held_top,
        "lift": lift,
    }


def finish(effector, protocol, calibration, grasp, approach, client, target, log, lifted) -> dict:
    """From the top of the lift: (arg: shed, and go back while nothing hangs), transfer,
    release; the outcome (:func:`pick`)."""
    control = grasp["control"]
    adaptive = dict.fromkeys(ADAPTIVE_KEYS[:3]) | {"n_sheds": 0, "current": 1.0, "regrasps": 0}
    if protocol == "arg":
        adaptive, lifted = _adaptive(
            effector, calibration, grasp, approach, client, target, log, lifted
        )
    lift = lifted["lift"]
    above_pad = np.array([PAD_CENTRE[0], PAD_CENTRE[1], max(lift[2], 0.08)])
    travel(effector, log, "transfer", above_pad, VERTICAL, control["transfer_s"])
    low = np.array([PAD_CENTRE[0], PAD_CENTRE[1], control["release_height_mm"] / 1000])
    travel(effector, log, "transfer", low, VERTICAL, 0.3)
    effector.magnet_on = False
    hold(effector, log, "release", 0.3)
    log.flush("release")
    if lifted["moved"] > KNOCKED_MM / 1000 and not lifted["held_early"]:
        failure = "knocked_off"
    elif not lifted["under"]:
        failure = "no_contact"
    elif not lifted["held_early"]:
        failure = "weak_hold"
    elif not lifted["held_top"]:
        failure = "lost_in_lift"
    else:
        failure = "lost_in_transfer"
    return {
        "misalignment_deg": lifted["misalignment_deg"],
        "failure": failure,
        "corrections": lifted["corrections"],
        "contact": lifted["contact"],
        "press_load_n": lifted["press_load_n"],
        **adaptive,
    }
