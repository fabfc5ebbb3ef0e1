"""The protocols as controllers: one pick, and what OLG, RG and ARG each do differently in it.

Every protocol runs the same pick from the same optical approach (paper, "Reactive Grasping
Protocol" and experiment; :func:`pick`):

1. ``move`` to ``standoff_mm`` off the aim along the approach axis;
2. the controller's **approach** (:meth:`Controller.approach`): RG (:class:`Reactive`) runs the
   reactive loop (:mod:`rsn.grasp.control.motions`: guarded approach, press, orientation servo)
   and grasps at its final contact. OLG (:class:`OpenLoop`) under ``control.olg_approach:
   guarded`` runs the same approach and press without the servo ("the RG protocol additionally
   used force sensors to correct the orientation", paper, experiment), so both press alike;
   under ``drive`` it travels ``press_mm`` past the estimated surface at ``approach_mm_s`` (the
   press then bounded only by the arm's force limit, :mod:`rsn.grasp.sim.end_effector`);
3. ``grasp`` (magnet on) and ``lift`` (:func:`approach_and_lift`);
4. the controller's step **after the lift** (:meth:`Controller.after_lift`): nothing, except
   under ARG (:class:`Adaptive`, :mod:`rsn.grasp.control.adaptive`), which sheds extra
   instruments and goes back down while nothing hangs;
5. ``transfer`` above the pad and ``release`` (magnet off) (:func:`finish`). The instruments on
   the pad are the outcome (success: at least one; false alarm: more).

A new protocol is one :class:`Controller` subclass in :data:`CONTROLLERS` and its name in the
trace format's :data:`rsn.grasp.analysis.traces.PROTOCOLS` (what a trace, simulated or a real
robot's log, may say) and in ``grasp.protocols``.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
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
from rsn.grasp.perception.camera import Approach
from rsn.grasp.sim.end_effector import EndEffector
from rsn.grasp.sim.geometry import VERTICAL, angle_between
from rsn.grasp.sim.piles import PAD_CENTRE, face_normal

KNOCKED_MM = 8.0  # the target moved this far before switch-on: knocked
ADAPTIVE_KEYS = ("sensed_g", "held_g", "one_g", "n_sheds", "current", "regrasps")
PRESS_LIMIT_M = 0.004  # the press stops this far past the guarded stop at the latest


@dataclass
class Pick:
    """One pick's rig and plan: what every step of it reads.

    ``grasp`` is the ``cfg.grasp`` mapping; ``target`` the target instrument's body;
    ``log`` the 5 Hz trace the pick writes to.
    """

    effector: EndEffector
    calibration: fz.Calibration
    grasp: dict[str, Any]
    approach: Approach
    client: int
    target: int
    log: Logger

    @property
    def control(self) -> dict[str, Any]:
        """The ``grasp.control`` settings (mm, s)."""
        return self.grasp["control"]


class Controller(ABC):
    """What a protocol does in a pick; the default is no step after the lift.

    ``lifts_as`` names the protocol this one is identical to up to the top of the lift (None:
    its own): a scene that runs both runs this one as a branch of that one's world there, so
    both share its approach, sensor noise and all (:mod:`rsn.grasp.studies.paired_scene`).
    """

    name: ClassVar[str]
    lifts_as: ClassVar[str | None] = None

    @abstractmethod
    def approach(self, pick: Pick, *, standoff: float) -> tuple[int, bool]:
        """From `standoff` (m) off the aim to where the magnet is switched on.

        Returns ``(corrections, contact)``: the servo's turns and whether a contact was sensed
        (True for a controller that senses none).
        """

    def after_lift(self, pick: Pick, lifted: dict) -> tuple[dict, dict]:
        """At the top of the lift: ``(adaptive keys, lifted)`` (:data:`ADAPTIVE_KEYS`)."""
        return _not_adaptive(), lifted


class Reactive(Controller):
    """RG: the guarded approach, the press, and the orientation servo to a flush face."""

    name = "rg"
    servo = True

    def approach(self, pick: Pick, *, standoff: float) -> tuple[int, bool]:
        gains = Gains.from_config(pick.control)
        tare = guarded_approach(
            pick.effector,
            pick.log,
            pick.calibration,
            gains,
            pick.approach.aim,
            pick.approach.rotation,
            standoff=standoff,
            overtravel=pick.control["overtravel_mm"] / 1000,
        )
        if tare is None:
            return 0, False
        press(pick.effector, pick.log, pick.calibration, gains, tare=tare, limit=PRESS_LIMIT_M)
        if not self.servo:
            return 0, True
        return servo_flush(pick.effector, pick.log, pick.calibration, gains, tare=tare), True


class OpenLoop(Reactive):
    """OLG: the optical approach executed as planned, no orientation correction.

    ``control.olg_approach``: ``drive`` travels ``press_mm`` past the estimated surface at
    ``approach_mm_s``; ``guarded`` stops and presses as RG does (:class:`Reactive` without the
    servo).
    """

    name = "olg"
    servo = False

    def approach(self, pick: Pick, *, standoff: float) -> tuple[int, bool]:
        if pick.control["olg_approach"] != "drive":
            return super().approach(pick, standoff=standoff)
        control, rotation = pick.control, pick.approach.rotation
        travel(
            pick.effector,
            pick.log,
            "approach",
            pick.approach.aim - rotation[:, 2] * control["press_mm"] / 1000,
            rotation,
            (standoff + control["press_mm"] / 1000) / (control["approach_mm_s"] / 1000),
        )
        return 0, True


class Adaptive(Reactive):
    """ARG: RG up to the top of the lift; then shed by the magnet's current, and regrasp.

    From the top of the lift (:mod:`rsn.grasp.control.adaptive`): shed; while nothing hangs (an
    empty lift, or all shed) go back down under RG's approach, at most ``regrasps`` times. The
    keys: the first reading, the last load, all sheds, the lowest current; and the last lift.
    Under ARG the target's type is ``log.fields["instrument"]`` when the log has one.
    """

    name = "arg"
    lifts_as = "rg"

    def after_lift(self, pick: Pick, lifted: dict) -> tuple[dict, dict]:
        settings = AdaptiveParams.from_config(pick.grasp["adaptive"])
        instrument = pick.log.fields.get("instrument")
        report = shed(pick.effector, pick.log, pick.calibration, settings, instrument=instrument)
        first, sheds, lowest, regrasps = (
            report["sensed_g"],
            report["n_sheds"],
            report["current"],
            0,
        )
        while report["held_g"] < settings.margin_g and regrasps < settings.regrasps:
            regrasps += 1
            pick.effector.magnet_on = False
            lifted = approach_and_lift(pick, self)
            report = shed(
                pick.effector, pick.log, pick.calibration, settings, instrument=instrument
            )
            sheds, lowest = sheds + report["n_sheds"], min(lowest, report["current"])
        report |= {"sensed_g": first, "n_sheds": sheds, "current": lowest, "regrasps": regrasps}
        return {key: report[key] for key in ADAPTIVE_KEYS}, lifted


CONTROLLERS: dict[str, Controller] = {c.name: c() for c in (OpenLoop, Reactive, Adaptive)}


def controller(name: str) -> Controller:
    """The controller of protocol `name`; ValueError naming the known ones otherwise."""
    if name not in CONTROLLERS:
        raise ValueError(f"protocol {name!r}: no controller; known: {sorted(CONTROLLERS)}")
    return CONTROLLERS[name]


def _not_adaptive() -> dict:
    return dict.fromkeys(ADAPTIVE_KEYS[:3]) | {"n_sheds": 0, "current": 1.0, "regrasps": 0}


def _position(client: int, body: int) -> np.ndarray:
    return np.asarray(pb.getBasePositionAndOrientation(body, physicsClientId=client)[0])


def pick(state: Pick, protocol: Controller) -> dict:
    """Run one pick of `state` under `protocol`; the outcome at each stage.

    Returns ``misalignment_deg`` (face to the target's face at switch-on), ``failure`` (the
    first stage that failed, :data:`rsn.grasp.analysis.outcomes.FAILURES`, for a trial that picks
    nothing), ``corrections``, ``contact``, ``press_load_n`` and :data:`ADAPTIVE_KEYS` (None, and
    ``n_sheds`` 0, ``current`` 1 and ``regrasps`` 0, but under ARG; after an ARG regrasp the outcome
    is the regrasp's).
    """
    return finish(state, protocol, approach_and_lift(state, protocol))


def approach_and_lift(state: Pick, protocol: Controller) -> dict:
    """Steps 1-3 (module doc): move, the controller's approach, switch on, lift.

    Returns what :func:`finish` needs: ``misalignment_deg``, ``corrections``, ``contact``,
    ``press_load_n`` (the largest guard read's summed axial load from the approach to the end
    of the grasp, N), ``under``, ``moved``, ``held_early``, ``held_top`` and ``lift`` (the
    wrist's top, (3,)).
    """
    effector, log, control = state.effector, state.log, state.control
    rotation, aim = state.approach.rotation, state.approach.aim
    standoff = control["standoff_mm"] / 1000
    start = aim + rotation[:, 2] * standoff
    before = _position(state.client, state.target)
    travel(
        effector, log, "move", np.array([*start[:2], start[2] + 0.05]), rotation, control["move_s"]
    )
    travel(effector, log, "move", start, rotation, control["move_s"] / 2)
    effector.peak_load = 0.0  # the press's load, from the approach to the end of the grasp
    corrections, contact = protocol.approach(state, standoff=standoff)
    _, disc = effector.actual_face()
    faced = effector.face_contact()
    under = bool(
        np.any((faced.bodies == state.target) & (faced.gaps < effector.params.magnet.reach))
    )
    # Only where the face touches the target is there an alignment to speak of.
    misalignment = (
        float(
            np.degrees(
                angle_between(
                    disc[:, 2], face_normal(state.client, state.target), unsigned_axis=True
                )
            )
        )
        if under
        else float("nan")
    )
    moved = np.linalg.norm(_position(state.client, state.target)[:2] - before[:2])
    effector.magnet_on = True
    hold(effector, log, "grasp", 0.2)
    press_load = effector.peak_load
    effector.rebase()
    lift = effector.position + np.array([0.0, 0.0, control["lift_mm"] / 1000])
    # Back out along the face axis first (out of a standing group), then up.
    early = effector.position + effector.rotation[:, 2] * 0.015
    travel(effector, log, "lift", early, effector.rotation.copy(), control["lift_s"] / 2)
    held_early = state.target in effector.magnet.held
    travel(effector, log, "lift", lift, effector.rotation.copy(), control["lift_s"])
    held_top = state.target in effector.magnet.held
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


def finish(state: Pick, protocol: Controller, lifted: dict) -> dict:
    """Steps 4-5 from the top of the lift: the controller's step, transfer, release; the
    outcome (:func:`pick`)."""
    effector, log, control = state.effector, state.log, state.control
    adaptive, lifted = protocol.after_lift(state, lifted)
    lift = lifted["lift"]
    above_pad = np.array([PAD_CENTRE[0], PAD_CENTRE[1], max(lift[2], 0.08)])
    travel(effector, log, "transfer", above_pad, VERTICAL, control["transfer_s"])
    low = np.array([PAD_CENTRE[0], PAD_CENTRE[1], control["release_height_mm"] / 1000])
    travel(effector, log, "transfer", low, VERTICAL, 0.3)
    effector.magnet_on = False
    hold(effector, log, "release", 0.3)
    log.flush("release")
    return {
        "misalignment_deg": lifted["misalignment_deg"],
        "failure": _failure(lifted),
        "corrections": lifted["corrections"],
        "contact": lifted["contact"],
        "press_load_n": lifted["press_load_n"],
        **adaptive,
    }


def _failure(lifted: dict) -> str:
    # The first stage that went wrong, for a pick that puts nothing on the pad.
    if lifted["moved"] > KNOCKED_MM / 1000 and not lifted["held_early"]:
        return "knocked_off"
    if not lifted["under"]:
        return "no_contact"
    if not lifted["held_early"]:
        return "weak_hold"
    if not lifted["held_top"]:
        return "lost_in_lift"
    return "lost_in_transfer"
