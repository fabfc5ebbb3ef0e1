"""Frames and rotations of the rig: one convention, one exact relative rotation.

Conventions. A *frame* is a rotation matrix ``R`` ``(3, 3)`` whose columns are the frame's
axes in world coordinates; a point ``p`` given in the frame is ``R @ p`` in the world. The
end effector's frame has ``z`` along the disc's axis, from the magnet face towards the wrist
(so the face points along ``-z``), and ``x`` towards the "up" sensor. Quaternions are
pybullet's ``(x, y, z, w)``.

A body-fixed turn (about an axis given in the current frame) composes on the right:
``R_new = R @ axis_angle(axis, angle)``. :func:`relative_rotation` is its exact inverse:
``R_start @ axis_angle(*relative_rotation(R_start, R_end)) == R_end``.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from scipy.spatial.transform import Rotation


def axis_angle(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rotation matrix ``(3, 3)`` of `angle` radians about `axis` ``(3,)`` (Rodrigues).

    Raises
    ------
    ValueError
        A zero `axis` with a nonzero `angle` (no direction to turn about).
    """
    return _rodrigues(_cross_matrix(axis, angle), angle)


def _cross_matrix(axis, angle: float) -> np.ndarray | None:
    # The unit axis's cross-product matrix K (None: no turn), once per axis.
    axis = np.asarray(axis, dtype=float)
    norm = np.linalg.norm(axis)
    if norm < 1e-12:
        if abs(angle) > 1e-12:
            raise ValueError(f"axis_angle: zero axis for a turn of {angle} rad")
        return None
    x, y, z = axis / norm
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def _rodrigues(cross: np.ndarray | None, angle: float) -> np.ndarray:
    if cross is None:
        return np.eye(3)
    return np.eye(3) + np.sin(angle) * cross + (1 - np.cos(angle)) * cross @ cross


def relative_rotation(start: np.ndarray, end: np.ndarray) -> tuple[np.ndarray, float]:
    """The body-fixed turn from frame `start` to frame `end`: unit axis ``(3,)`` and angle.

    ``start @ axis_angle(axis, angle)`` equals `end` (to rounding). The axis is in `start`'s
    frame; the angle lies in ``[0, pi]`` (scipy's rotation vector, robust up to a half turn).
    """
    relative = np.asarray(start, dtype=float).T @ np.asarray(end, dtype=float)
    vector = Rotation.from_matrix(relative).as_rotvec()
    angle = float(np.linalg.norm(vector))
    if angle < 1e-12:
        return np.array([0.0, 0.0, 1.0]), 0.0
    return vector / angle, angle


def rotation_vector(m: list[list[float]]) -> tuple[float, float, float]:
    """The rotation vector (axis times angle) of a rotation by less than a half turn.

    The fast closed form for the small turns of a spring mount (the disc against its wrist),
    on a matrix ``(3, 3)`` as nested lists of floats (``array.tolist()``), in Python floats:
    it runs every physics step. :func:`relative_rotation` handles any turn.
    """
    vee = ((m[2][1] - m[1][2]) / 2, (m[0][2] - m[2][0]) / 2, (m[1][0] - m[0][1]) / 2)
    sine = math.sqrt(vee[0] * vee[0] + vee[1] * vee[1] + vee[2] * vee[2])
    if sine < 1e-12:
        return vee
    ratio = math.atan2(sine, (m[0][0] + m[1][1] + m[2][2] - 1) / 2) / sine
    return (vee[0] * ratio, vee[1] * ratio, vee[2] * ratio)


def slerp(start: np.ndarray, end: np.ndarray) -> Callable[[float], np.ndarray]:
    """The frame a fraction ``s`` in ``[0, 1]`` of the way from `start` to `end`, as ``f(s)``.

    The relative rotation is found once: a travel reads its frame at every guard read.
    """
    start = np.asarray(start, dtype=float)
    axis, angle = relative_rotation(start, end)
    cross = _cross_matrix(axis, angle)
    return lambda s: start @ _rodrigues(cross, s * angle)


def frame_from_axis(axis: np.ndarray, roll_reference: np.ndarray | None = None) -> np.ndarray:
    """A frame ``(3, 3)`` whose ``z`` column is the unit vector along `axis`.

    Its ``x`` column (the "up" sensor's direction) is the part of `roll_reference` (default
    world ``x``) perpendicular to `axis` (world ``y`` when `roll_reference` is along `axis`).
    """
    z = np.asarray(axis, dtype=float)
    z = z / np.linalg.norm(z)
    reference = np.array([1.0, 0.0, 0.0]) if roll_reference is None else np.asarray(roll_reference)
    x = reference - z * (reference @ z)
    if np.linalg.norm(x) < 1e-6:
        x = np.array([0.0, 1.0, 0.0]) - z * z[1]
    x = x / np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


VERTICAL = frame_from_axis(np.array([0.0, 0.0, 1.0]))  # face down: the ready pose


def quaternion(rotation: np.ndarray) -> tuple[float, float, float, float]:
    """The pybullet quaternion ``(x, y, z, w)`` of a rotation matrix ``(3, 3)``."""
    m = np.asarray(rotation, dtype=float)
    w = np.sqrt(max(0.0, 1 + m[0, 0] + m[1, 1] + m[2, 2])) / 2
    x = np.copysign(np.sqrt(max(0.0, 1 + m[0, 0] - m[1, 1] - m[2, 2])) / 2, m[2, 1] - m[1, 2])
    y = np.copysign(np.sqrt(max(0.0, 1 - m[0, 0] + m[1, 1] - m[2, 2])) / 2, m[0, 2] - m[2, 0])
    z = np.copysign(np.sqrt(max(0.0, 1 - m[0, 0] - m[1, 1] + m[2, 2])) / 2, m[1, 0] - m[0, 1])
    return (float(x), float(y), float(z), float(w))


def matrix(quaternion_xyzw) -> np.ndarray:
    """The rotation matrix ``(3, 3)`` of a pybullet quaternion ``(x, y, z, w)``."""
    return np.array(matrix_rows(quaternion_xyzw))


def matrix_rows(quaternion_xyzw) -> list[list[float]]:
    """:func:`matrix` as nested lists of Python floats (bit-identical; for the per-step rig)."""
    x, y, z, w = (float(q) for q in quaternion_xyzw)
    norm = math.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = x / norm, y / norm, z / norm, w / norm
    return [
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ]


def angle_between(a: np.ndarray, b: np.ndarray, *, unsigned_axis: bool = False) -> float:
    """Angle in radians between vectors `a` and `b` ``(3,)``.

    With `unsigned_axis` the vectors are lines (a face normal has no preferred sign): the
    result lies in ``[0, pi/2]``.
    """
    cosine = float(np.dot(a, b) / (np.linalg.norm(a) * np.linalg.norm(b)))
    if unsigned_axis:
        cosine = abs(cosine)
    return float(np.arccos(np.clip(cosine, -1.0, 1.0)))
