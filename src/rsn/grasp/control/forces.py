"""Force-sensor calibration, the paper's eq. 6 normalisation, and the contact normal.

Contact normal: the paper writes ``n = (beta^T beta)^-1 beta^T F`` with
``beta = [1, 0, F_up; -1, 0, F_down; 0, 1, F_left; 0, -1, F_right]``, which puts the forces in
the design matrix and on the right-hand side at once. We use the plane-fit reading of it: the
normalised force of each sensor is a height over the sensor's position in the wrist plane
(``(x, y)`` = up ``(1, 0)``, down ``(-1, 0)``, left ``(0, 1)``, right ``(0, -1)``, the first
two columns of beta), a plane ``F = a x + b y + c`` is fitted by least squares over the four
sensors (design ``[x, y, 1]``), and its normal ``(-a, -b, 1)`` is the contact normal in the
wrist frame. Equal forces give ``n`` along ``z`` (``theta = 0``); a force concentrated at one
sensor tilts ``n`` away from that sensor, i.e. towards the side the face must turn to.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

SENSOR_XY = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])  # up, down, left, right


@dataclass(frozen=True)
class Calibration:
    """Per-sensor raw readings at rest (``minimum``) and at single-sensor contact (``maximum``).

    Attributes
    ----------
    minimum, maximum : (4,) float64
        Raw readings (up, down, left, right).
    tilt_gain : float
        ``c`` of the theta-to-tilt mapping ``tan(tilt) = c tan(theta)`` (:func:`face_tilt`),
        fitted in the rig on the calibration plate.
    """

    minimum: np.ndarray
    maximum: np.ndarray
    tilt_gain: float = 1.0

    def __post_init__(self) -> None:
        for name in ("minimum", "maximum"):
            value = np.asarray(getattr(self, name), dtype=float)
            if value.shape != (4,) or not np.all(np.isfinite(value)):
                raise ValueError(f"calibration {name}: expected 4 finite readings, got {value}")
            object.__setattr__(self, name, value)
        bad = self.maximum <= self.minimum
        if bad.any():
            sensors = [s for s, b in zip(("up", "down", "left", "right"), bad, strict=True) if b]
            raise ValueError(
                f"calibration: maximum <= minimum for sensor(s) {sensors} "
                f"(min {self.minimum.round(4).tolist()}, max {self.maximum.round(4).tolist()}); "
                "the single-sensor contact must read more than the ready pose"
            )

    def to_dict(self) -> dict[str, list[float] | float]:
        """JSON-ready ``{"minimum": [...], "maximum": [...], "tilt_gain": c}``."""
        return {
            "minimum": self.minimum.tolist(),
            "maximum": self.maximum.tolist(),
            "tilt_gain": float(self.tilt_gain),
        }


def normalise(raw: np.ndarray, calibration: Calibration) -> np.ndarray:
    """Eq. 6: ``(raw - min) / (max - min)`` clipped to ``[0, 1]``.

    Parameters
    ----------
    raw : (..., 4) float
        Raw readings (up, down, left, right).
    calibration : Calibration

    Returns
    -------
    (..., 4) float64 in [0, 1]
    """
    raw = np.asarray(raw, dtype=float)
    span = calibration.maximum - calibration.minimum
    return np.clip((raw - calibration.minimum) / span, 0.0, 1.0)


def contact_normal(forces: np.ndarray) -> np.ndarray:
    """The unit contact normal ``(3,)`` in the wrist frame from four normalised forces ``(4,)``.

    Least-squares plane ``F = a x + b y + c`` over the sensor positions; normal ``(-a, -b, 1)``.
    """
    forces = np.asarray(forces, dtype=float)
    if forces.shape != (4,):
        raise ValueError(
            f"contact_normal: expected 4 forces (up, down, left, right), got {forces.shape}"
        )
    design = np.column_stack([SENSOR_XY, np.ones(4)])
    (a, b, _), *_ = np.linalg.lstsq(design, forces, rcond=None)
    normal = np.array([-a, -b, 1.0])
    return normal / np.linalg.norm(normal)


def contact_angle(normal: np.ndarray) -> float:
    """Angle ``theta`` in radians between a unit normal and the wrist's ``z`` axis."""
    return float(np.arccos(np.clip(normal[2], -1.0, 1.0)))


def face_tilt(forces: np.ndarray, tilt_gain: float) -> tuple[float, np.ndarray]:
    """The face's tilt against the surface it is pressed on, from four normalised forces.

    The theta-to-tilt mapping. Pressed flush, the disc tilts on its sensor springs by the
    angle between wrist and surface; a sensor pair's force difference is then
    ``2 k r_s tan(tilt)`` and the plane fit's slope that difference over the calibration span,
    so ``tan(tilt) = c tan(theta)`` with ``c = span / (k r_s)`` (:mod:`rsn.grasp.sim.end_effector`).
    ``c`` is fitted on the calibration plate
    (:func:`rsn.grasp.control.sensor_calibration.calibrate`). The tilt is about ``z x n``: turning
    the wrist by it about that axis brings it flush. Beyond the linear range (the disc on its rim)
    the estimate is a lower bound in the right direction.

    Returns
    -------
    tilt : float
        Radians.
    axis : (3,) float64
        Unit turn axis in the wrist frame (``x`` when the tilt is zero).
    """
    normal = contact_normal(forces)
    tilt = float(np.arctan(tilt_gain * np.tan(contact_angle(normal))))
    axis = np.array([-normal[1], normal[0], 0.0])
    norm = np.linalg.norm(axis)
    return tilt, (axis / norm if norm > 1e-12 else np.array([1.0, 0.0, 0.0]))
