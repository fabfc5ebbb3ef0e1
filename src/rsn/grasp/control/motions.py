"""The arm's motions and the reactive loop, on an :class:`rsn.grasp.sim.end_effector.EndEffector`.

Sensing rates. The trace is the paper's: every 5 Hz sample a row of raw and eq. 6 normalised
readings (:class:`Logger`). The guarded moves read the same sensors at ``guard_hz`` (a real
arm's guarded move stops in its servo loop): at 5 Hz a 25 mm/s approach moves 5 mm between
samples, and a stiff sensor mount (16 N/mm) would be crushed long before the next one.

The reactive loop (paper, "Reactive Grasping Protocol", Figure 9), as run here:

1. :func:`guarded_approach`: along the face axis, fast to ``slow_mm`` before the estimated
   surface, then slowly; stop at the first read whose normalised forces sum to
   ``contact_threshold`` more than at the approach's start (the "sharp increase"; the tare:
   tilted off the ready pose where eq. 6's minimum is taken, the disc's own weight loads the
   sensors differently, by more than the threshold on an oblique approach to a standing pile,
   so an absolute threshold would call contact before any touch).
2. :func:`press`: on to ``press_threshold`` above the tare (about 2 N), so that the disc seats
   on its springs.
3. :func:`servo_flush`: the tilt estimate (:func:`rsn.grasp.control.forces.face_tilt`, theta against
   ``theta_r = 0``) turns the wrist about the contact point (the centre of pressure the sensors
   give), a fraction ``servo_gain`` of the estimate per read and at most ``turn_rate``, holding
   the press; done when the estimate stays within the tolerance for ``settle_reads`` reads.
   On the rim the estimate is a lower bound, so the turns never overshoot; flush, it is the
   remaining tilt.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from rsn.grasp.analysis.traces import NORMALISED, RAW
from rsn.grasp.control import forces as fz
from rsn.grasp.sim.end_effector import SENSOR_DIRECTIONS, EndEffector
from rsn.grasp.sim.geometry import axis_angle, slerp


class Logger:
    """The 5 Hz trace: averages the guard reads of each sample period into one row."""

    def __init__(self, effector: EndEffector, calibration: fz.Calibration, fields: dict) -> None:
        self.effector, self.calibration, self.fields = effector, calibration, fields
        self.rows: list[dict[str, Any]] = []
        self._pending: list[np.ndarray] = []
        self._time = 0.0

    def add(self, phase: str, reads: list[tuple[float, np.ndarray]]) -> None:
        """Take guard reads ``(time, loads)`` of `phase`; emit a row per full sample period."""
        every = self.effector.params.reads_per_sample
        for time, load in reads:
            self._pending.append(load)
            self._time = time
            if len(self._pending) == every:
                self._emit(phase)

    def _emit(self, phase: str) -> None:
        raw = self.effector.read(np.mean(self._pending, axis=0))
        self._pending = []
        normalised = fz.normalise(raw, self.calibration)
        self.rows.append(
            {
                **self.fields,
                "time_s": round(self._time, 6),
                "phase": phase,
                **dict(zip(RAW, raw.tolist(), strict=True)),
                **dict(zip(NORMALISED, normalised.tolist(), strict=True)),
                "theta_deg": np.degrees(fz.contact_angle(fz.contact_normal(normalised))),
            }
        )

    def relabel(self, fields: dict) -> None:
        """Give the trace new per-trial fields, on the rows so far and on those to come."""
        self.fields = fields
        for row in self.rows:
            row.update(fields)

    def flush(self, phase: str) -> None:
        """Emit what is pending as a (shorter) sample of `phase`."""
        if self._pending:
            self._emit(phase)


@dataclass(frozen=True)
class Gains:
    """The reactive loop's settings (``cfg.grasp.control``; mm, mm/s, degrees, seconds)."""

    approach_mm_s: float
    accel_mm_s2: float
    slow_mm: float
    slow_mm_s: float
    contact_threshold: float
    press_threshold: float
    theta_r_deg: float
    tolerance_deg: float
    servo_gain: float
    turn_rate_deg_s: float
    settle_reads: int
    servo_s: float

    @classmethod
    def from_config(cls, cfg) -> Gains:
        """Build from the ``grasp.control`` mapping."""
        values = {key: float(cfg[key]) for key in cls.__dataclass_fields__}
        values["settle_reads"] = int(cfg["settle_reads"])
        return cls(**values)


def _min_jerk(s: float) -> float:
    return 10 * s**3 - 15 * s**4 + 6 * s**5


def travel(effector: EndEffector, log: Logger, phase: str, position, rotation, seconds) -> None:
    """Minimum-jerk wrist motion to a pose (position linear, frame by slerp), from where the
    wrist is."""
    effector.rebase()
    start, start_rotation = effector.position.copy(), effector.rotation.copy()
    position = np.asarray(position, dtype=float)
    reads = max(1, int(np.ceil(seconds * effector.params.guard_hz)))
    frame = slerp(start_rotation, rotation)

    def target(s):
        s = _min_jerk(s)
        return start + s * (position - start), frame(s)

    log.add(phase, effector.follow(target, reads))


def hold(effector: EndEffector, log: Logger, phase: str, seconds: float) -> np.ndarray:
    """Hold the wrist still; returns the mean loads ``(4,)`` of the last read."""
    reads = max(1, int(round(seconds * effector.params.guard_hz)))
    effector.rebase()
    position, rotation = effector.position.copy(), effector.rotation.copy()
    reads_ = effector.follow(lambda s: (position, rotation), reads)
    log.add(phase, reads_)
    return reads_[-1][1]


def _normalised(effector: EndEffector, calibration: fz.Calibration, loads) -> np.ndarray:
    return fz.normalise(effector.read(loads), calibration)


def guarded_approach(
    effector, log, calibration, gains: Gains, aim, rotation, *, standoff, overtravel
) -> float | None:
    """Approach `aim` along the face axis from `standoff` m; stop at first touch.

    Returns the tare (the normalised forces' sum at the approach's start, which the press and
    the servo measure from) when contact was found before `overtravel` m past `aim`, else None.
    """
    axis = rotation[:, 2]
    tare = None
    rate = effector.params.guard_hz
    offset, speed = standoff, 0.0
    slow_from = gains.slow_mm / 1000
    # Speed changes ramp at accel_mm_s2: a step change would jerk the disc on its springs
    # into a load as large as a touch.
    ramp = gains.accel_mm_s2 / rate
    while offset > -overtravel:
        wanted = gains.approach_mm_s if offset > slow_from else gains.slow_mm_s
        speed = float(np.clip(wanted, speed - ramp, speed + ramp))
        offset -= speed / 1000 / rate
        position = aim + axis * offset
        reads = effector.follow(lambda s, p=position: (p, rotation), 1)
        log.add("approach", reads)
        forces_sum = float(_normalised(effector, calibration, reads[-1][1]).sum())
        if tare is None:
            tare = forces_sum
        elif forces_sum - tare >= gains.contact_threshold:
            log.flush("contact")
            return tare
    return None


def press(effector, log, calibration, gains: Gains, *, tare: float, limit: float) -> None:
    """Advance along the face axis at the slow speed until the press threshold above `tare`
    (:func:`guarded_approach`) or `limit` m."""
    axis = effector.rotation[:, 2]
    step = gains.slow_mm_s / 1000 / effector.params.guard_hz
    travelled = 0.0
    while travelled < limit:
        position = effector.position - axis * step
        travelled += step
        reads = effector.follow(lambda s, p=position: (p, effector.rotation), 1)
        log.add("contact", reads)
        if _normalised(effector, calibration, reads[-1][1]).sum() - tare >= gains.press_threshold:
            return


def centre_of_pressure(effector: EndEffector, loads: np.ndarray) -> np.ndarray:
    """World point ``(3,)`` on the face where the sensors' loads put the contact."""
    p = effector.params
    total = max(float(loads.sum()), 1e-6)
    xy = (loads[:, None] * SENSOR_DIRECTIONS).sum(axis=0) * p.sensor_radius / total
    radius = np.linalg.norm(xy)
    if radius > p.disc_radius:
        xy = xy * p.disc_radius / radius
    return effector.wrist_position + effector.rotation[:, :2] @ xy


def servo_flush(effector, log, calibration, gains: Gains, *, tare: float) -> int:
    """Turn the wrist about the contact until the force plane is level (module doc, step 3);
    the press is kept at ``press_threshold`` above `tare` (:func:`guarded_approach`).

    Returns the number of 5 Hz samples spent turning (the trial's ``corrections``).
    """
    rate = effector.params.guard_hz
    tolerance = np.radians(gains.tolerance_deg)
    theta_r = np.radians(gains.theta_r_deg)
    max_turn = np.radians(gains.turn_rate_deg_s) / rate
    settled, turning_reads = 0, 0
    for _ in range(int(gains.servo_s * rate)):
        reads = effector.follow(lambda s: (effector.position, effector.rotation), 1)
        log.add("correct", reads)
        loads = reads[-1][1]
        forces = _normalised(effector, calibration, loads)
        forces_sum = float(forces.sum())
        tilt, axis = fz.face_tilt(forces, calibration.tilt_gain)
        error = tilt - theta_r
        if abs(error) <= tolerance:
            settled += 1
            if settled >= gains.settle_reads:
                break
            continue
        settled = 0
        turning_reads += 1
        if forces_sum - tare < gains.press_threshold:  # keep the press while turning
            effector.position = effector.position - effector.rotation[:, 2] * (
                gains.slow_mm_s / 1000 / rate
            )
        turn = min(gains.servo_gain * error, max_turn)
        pivot = centre_of_pressure(effector, loads)
        world_turn = effector.rotation @ axis_angle(axis, turn) @ effector.rotation.T
        effector.rotation = effector.rotation @ axis_angle(axis, turn)
        effector.position = pivot + world_turn @ (effector.position - pivot)
    log.flush("correct")
    return int(np.ceil(turning_reads / effector.params.reads_per_sample))
