"""The adaptive protocol ``arg``: shed extra instruments by lowering the magnet's current.

The paper's future work ("an adaptive force controller to ensure one instrument being picked
up every time"). ``arg`` is RG (:mod:`rsn.grasp.control.motions`: approach, press, align) up to the
top of RG's lift, switched on at full current; then the current is the control variable. Pull falls
with the square of the current (:mod:`rsn.grasp.sim.magnet`), so a part seated on a small share of
the face, or hanging off the edge, lets go at a current where the aligned target still holds. The
state machine (every threshold in ``cfg.grasp.adaptive``)::

    LIFTED --level_s--> LEVEL: turn the face down (the frame the empty reading was taken in)
    LEVEL --sense_s--> SENSE: held load W = mean over the last window_reads guard reads
    SENSE: W <= one + margin ------------------------------------------> TRANSFER
    SENSE: W >  one + margin --> SHED: current = start_current, then -= current_step;
          after each step W over window_reads reads once settle_reads reads have passed
    SHED: W <= one + margin, or current == min_current ------clear_s--> RESTORE
    RESTORE: current = 1 (full hold for the transfer's accelerations) ----> TRANSFER
    SENSE or RESTORE: W < margin (nothing hangs: an empty lift, or the shedding let go of
          everything), fewer than `regrasps` so far
          --> REGRASP: magnet off, RG's approach and lift from the same plan --> LEVEL

``one`` is the weight of one instrument of the target's type, from a per-type mass table
(``masses_g``: catalogue masses; the type is what recognition gives the robot); ``margin``
is ``margin_g`` (half the lightest instrument, so a single scalpel more is seen). The robot
reads only its four sensors: never which bodies it holds or their true masses.

Held load (:func:`held_load`). Face down, the disc hangs on its sensor springs; each sensor
reads ``gain_i (preload + L_i)``. The calibration's empty reading
(:mod:`rsn.grasp.control.sensor_calibration`: face down, in the air) is ``gain_i (preload - D / 4)``
with ``D`` the disc's weight, so it gives each sensor's gain from the rig's own constants (preload,
disc mass), and ``W = -sum_i L_i - D``. The sum cancels the tilting moment of an off-centre load
exactly; an off-centre hang shows in the pairs' differences (``moment_nm``, reported, not used: a
target held off its centre of mass gives a larger moment than a scalpel beside it).

If the current falls to ``min_current`` without the load falling to one instrument, the
controller transfers what it holds (a false alarm it could not shed); if the target lets go
first (its seat is the weaker one), what is left is transferred: the pad sees one instrument,
not necessarily the target. If nothing hangs (the lift came up empty, or the target went with
the extra), it goes back down for it (REGRASP, in :func:`rsn.grasp.control.protocols.finish`):
the target lies on or fell back onto the pile it came from, where RG's guarded approach along the
same axis finds it (or whatever now lies there) and its loop aligns the face again. RG, which weighs
nothing, cannot tell an empty lift from a full one.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rsn.grasp.control import forces as fz
from rsn.grasp.control.motions import Logger, hold, travel
from rsn.grasp.sim.end_effector import EndEffector
from rsn.grasp.sim.geometry import VERTICAL
from rsn.grasp.sim.magnet import GRAVITY

SHED_PHASE = "shed"


@dataclass(frozen=True)
class AdaptiveParams:
    """The controller's settings (``cfg.grasp.adaptive``; seconds, grams, current shares)."""

    level_s: float
    sense_s: float
    window_reads: int
    settle_reads: int
    start_current: float
    current_step: float
    min_current: float
    clear_s: float
    margin_g: float
    regrasps: int
    masses_g: dict[str, float]

    @classmethod
    def from_config(cls, cfg) -> AdaptiveParams:
        """Build from the ``grasp.adaptive`` mapping; raise ValueError on a bad setting."""
        values = {k: float(cfg[k]) for k in cls.__dataclass_fields__ if k != "masses_g"}
        values["window_reads"] = int(cfg["window_reads"])
        values["settle_reads"] = int(cfg["settle_reads"])
        values["regrasps"] = int(cfg["regrasps"])
        masses = {str(name): float(mass) for name, mass in cfg["masses_g"].items()}
        if not 0.0 < values["min_current"] <= 1.0:
            raise ValueError(
                f"grasp.adaptive.min_current = {values['min_current']}: must lie in (0, 1]"
            )
        if values["window_reads"] < 1 or not 0 < values["current_step"] < 1:
            raise ValueError("grasp.adaptive: need window_reads >= 1 and current_step in (0, 1)")
        if not masses or min(masses.values()) <= 0:
            raise ValueError(f"grasp.adaptive.masses_g = {masses}: need positive masses")
        return cls(**values, masses_g=masses)

    def one_instrument(self, instrument: str | None, first_load_g: float) -> float:
        """The mass (g) of one instrument of type `instrument`; without a type, the table's
        mass nearest the first sensed load (the type that best explains it)."""
        if instrument is None:
            return min(self.masses_g.values(), key=lambda mass: abs(mass - first_load_g))
        if instrument not in self.masses_g:
            raise ValueError(
                f"grasp.adaptive.masses_g has no {instrument!r}; types: {sorted(self.masses_g)}"
            )
        return self.masses_g[instrument]


def held_load(raw: np.ndarray, calibration: fz.Calibration, params) -> tuple[float, float]:
    """Held weight (N) and off-axis moment (N m) from raw readings ``(4,)``, face down.

    Parameters
    ----------
    raw : (4,) float
        Raw readings (up, down, left, right) with the face pointing down.
    calibration : rsn.grasp.control.forces.Calibration
        Its ``minimum`` is the empty reading (face down, in the air).
    params : rsn.grasp.sim.end_effector.RigParams
        The rig's preload and disc mass.
    """
    disc = params.disc_mass * GRAVITY
    scale = calibration.minimum / (params.sensor_preload - disc / 4)
    loads = np.asarray(raw, float) / scale - params.sensor_preload
    up, down, left, right = loads
    moment = np.hypot(up - down, left - right) * params.sensor_radius
    return float(-loads.sum() - disc), float(moment)


def shed(
    effector: EndEffector,
    log: Logger,
    calibration: fz.Calibration,
    settings: AdaptiveParams,
    *,
    instrument: str | None,
) -> dict:
    """Run LEVEL, SENSE and (when more than one instrument hangs) SHED and RESTORE.

    Returns
    -------
    dict
        ``sensed_g`` (first held load), ``held_g`` (after shedding), ``one_g`` (the expected
        single instrument), ``moment_nmm`` (first off-axis moment, N mm), ``current`` (the
        lowest current share reached) and ``n_sheds`` (drops of at least ``margin_g`` seen
        while the current fell).
    """
    params = effector.params
    travel(effector, log, "lift", effector.position, VERTICAL, settings.level_s)

    def sense(reads: int) -> tuple[float, float]:
        loads = []
        for _ in range(max(1, reads)):
            read = effector.follow(lambda s: (effector.position, effector.rotation), 1)
            log.add(SHED_PHASE, read)
            loads.append(held_load(effector.read(read[-1][1]), calibration, params))
        weight, moment = np.mean(loads[-settings.window_reads :], axis=0)
        return 1000 * float(weight) / GRAVITY, 1000 * float(moment)

    sensed, moment = sense(int(round(settings.sense_s * params.guard_hz)))
    one = settings.one_instrument(instrument, sensed)
    limit, held, level, drops, current = one + settings.margin_g, sensed, sensed, 0, 1.0
    step_to = min(settings.start_current, 1.0)
    while held > limit and current > settings.min_current:
        current = max(settings.min_current, step_to)
        step_to = current - settings.current_step
        effector.magnet.current = current
        held, _ = sense(settings.settle_reads + settings.window_reads)
        if held < level - settings.margin_g:
            drops, level = drops + 1, held
    if current < 1.0:
        hold(effector, log, SHED_PHASE, settings.clear_s)
        effector.magnet.current = 1.0
    return {
        "sensed_g": sensed,
        "held_g": held,
        "one_g": one,
        "moment_nmm": moment,
        "current": current,
        "n_sheds": drops,
    }
