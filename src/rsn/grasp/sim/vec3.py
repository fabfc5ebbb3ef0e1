"""3-vectors as tuples of Python floats, for the rig's per-physics-step arithmetic.

Why: the rig's loop works on 3-vectors every physics step, where a numpy call costs more than
its arithmetic. Each function rounds exactly as its numpy counterpart on ``(3,)`` float64
arrays, so a switch between the two changes no result: elementwise operations are the same
IEEE operations; :func:`dot` sums left to right as numpy's ``a @ b`` (BLAS ``ddot``) does for
three terms; :func:`cross` takes numpy's products and differences. Matrix products are not
here: BLAS computes them with fused multiply-adds, which Python floats cannot reproduce.
"""

from __future__ import annotations

Vector = tuple[float, float, float]


def dot(a: Vector, b: Vector) -> float:
    """``a @ b``."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def add(a: Vector, b: Vector) -> Vector:
    """``a + b``."""
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def sub(a: Vector, b: Vector) -> Vector:
    """``a - b``."""
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def scale(a: Vector, factor: float) -> Vector:
    """``a * factor``."""
    return (a[0] * factor, a[1] * factor, a[2] * factor)


def cross(a: Vector, b: Vector) -> Vector:
    """``numpy.cross(a, b)``."""
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def along(axis: Vector, a: Vector) -> Vector:
    """The part ``axis * (axis @ a)`` of `a` along the unit `axis`."""
    return scale(axis, dot(axis, a))
