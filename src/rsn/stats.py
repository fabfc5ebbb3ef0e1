"""The grasping experiment's tests and intervals: rates, paired outcomes and per-type means.

* :func:`wilson_interval`: the Wilson score interval of a rate ``k / n`` (the score interval
  behaves at 0 and 1 and at small ``n``, where the Wald interval collapses; scipy's
  ``binomtest(...).proportion_ci(method="wilson")``).
* :func:`mcnemar_p`: the exact McNemar test on paired outcomes, one-sided (the paper's test is
  one-tailed): of the ``b + c`` discordant pairs, ``b`` favour the first protocol; under the null
  ``b ~ Binomial(b + c, 1/2)`` and ``p = P(B >= b)`` (``scipy.stats.binomtest``).
* :func:`paired_difference_interval`: Newcombe's interval for the difference of two paired
  rates (Newcombe 1998, *Statistics in Medicine* 17:2635, method 10: the two Wilson intervals
  combined with the phi correlation of the paired table).
* :func:`mean_interval`: the t interval of a mean (time per pick).
* :func:`per_type_t_test`: the paper's paired one-tailed t-test over the per-instrument-type
  success rates ("Reactive Grasping Experiment": p = 0.029), with a defined p when the
  per-type differences have no spread.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from scipy import stats

_SAME = 1e-12  # per-type differences closer than this are equal (floating-point rounding)


def wilson_interval(
    successes: int, trials: int, *, confidence: float = 0.95
) -> tuple[float, float] | None:
    """The Wilson score interval of the rate ``successes / trials``; None when ``trials == 0``.

    Parameters
    ----------
    successes, trials : int
        ``0 <= successes <= trials``.
    confidence : float, keyword-only
        Two-sided coverage, in (0, 1).

    Returns
    -------
    (low, high) : (float, float) or None
    """
    _check_confidence(confidence)
    if not 0 <= successes <= trials:
        raise ValueError(f"wilson_interval: need 0 <= successes <= trials: {successes}/{trials}")
    if trials == 0:
        return None
    ci = stats.binomtest(int(successes), int(trials)).proportion_ci(
        confidence_level=confidence, method="wilson"
    )
    return float(ci.low), float(ci.high)


def mcnemar_p(first_only: int, second_only: int) -> float:
    """Exact one-sided McNemar p that the first protocol succeeds more often than the second.

    Parameters
    ----------
    first_only : int
        Pairs where only the first protocol succeeded (``b``).
    second_only : int
        Pairs where only the second succeeded (``c``).

    Returns
    -------
    float
        ``P(B >= b)`` for ``B ~ Binomial(b + c, 1/2)``; 1.0 without discordant pairs (no
        evidence either way).
    """
    if first_only < 0 or second_only < 0:
        raise ValueError(f"mcnemar_p: negative pair counts {first_only}, {second_only}")
    discordant = first_only + second_only
    if discordant == 0:
        return 1.0
    return float(stats.binomtest(int(first_only), int(discordant), alternative="greater").pvalue)


def paired_difference_interval(
    table: np.ndarray, *, confidence: float = 0.95
) -> tuple[float, float] | None:
    """Newcombe's interval (method 10) for ``p1 - p2`` of two rates on the same pairs.

    Parameters
    ----------
    table : (2, 2) int array-like
        ``table[i, j]``: pairs with outcome ``i`` under the first protocol and ``j`` under the
        second, index 0 = success, 1 = failure (``table[0, 1]`` favours the first).
    confidence : float, keyword-only

    Returns
    -------
    (low, high) : (float, float) or None
        Clipped to [-1, 1]; None for an empty table.
    """
    table = np.asarray(table)
    if table.shape != (2, 2) or (table < 0).any():
        raise ValueError(f"paired_difference_interval: need a (2, 2) table of counts, got {table}")
    n = int(table.sum())
    if n == 0:
        return None
    first, second = int(table[0].sum()), int(table[:, 0].sum())
    p1, p2 = first / n, second / n
    low1, high1 = wilson_interval(first, n, confidence=confidence)
    low2, high2 = wilson_interval(second, n, confidence=confidence)
    phi = _phi(table)
    difference = p1 - p2
    below = (p1 - low1) ** 2 - 2 * phi * (p1 - low1) * (high2 - p2) + (high2 - p2) ** 2
    above = (p2 - low2) ** 2 - 2 * phi * (p2 - low2) * (high1 - p1) + (high1 - p1) ** 2
    return (
        max(-1.0, difference - math.sqrt(max(below, 0.0))),
        min(1.0, difference + math.sqrt(max(above, 0.0))),
    )


def mean_interval(values: Sequence[float], *, confidence: float = 0.95) -> dict | None:
    """Mean of `values` with its two-sided t interval: ``{"mean", "low", "high", "n"}``.

    None without values; the interval collapses to the mean with one value or no spread.
    """
    _check_confidence(confidence)
    values = np.asarray(values, float)
    if not len(values):
        return None
    mean = float(values.mean())
    half = 0.0
    if len(values) > 1:
        half = float(stats.t.ppf(0.5 + confidence / 2, len(values) - 1) * stats.sem(values))
    return {"mean": mean, "low": mean - half, "high": mean + half, "n": len(values)}


def per_type_t_test(first: Sequence[float], second: Sequence[float]) -> float | None:
    """One-tailed p of the paired t-test that `first` > `second` (per-type success rates).

    Parameters
    ----------
    first, second : (K,) float
        The per-instrument-type success rates of the two protocols, in the same type order.

    Returns
    -------
    float or None
        ``scipy.stats.ttest_rel(first, second, alternative="greater")``. When every per-type
        difference is the same value ``d`` the t statistic is undefined (zero spread): the p is
        then the test's limit, 0.0 for ``d > 0`` (every type favours the first), 1.0 for
        ``d < 0`` and 0.5 for ``d == 0`` (no difference at all); differences within 1e-12 of
        each other count as equal (rates such as 0.9 - 0.8 and 0.8 - 0.7 differ by rounding
        only). None with fewer than two types.
    """
    first, second = np.asarray(first, float), np.asarray(second, float)
    if first.shape != second.shape or first.ndim != 1:
        raise ValueError(f"per_type_t_test: need two (K,) arrays: {first.shape}, {second.shape}")
    if len(first) < 2:
        return None
    differences = first - second
    if np.ptp(differences) <= _SAME:
        common = float(np.mean(differences))
        return 0.0 if common > _SAME else 1.0 if common < -_SAME else 0.5
    return float(stats.ttest_rel(first, second, alternative="greater").pvalue)


def _phi(table: np.ndarray) -> float:
    # Newcombe's phi: the table's correlation, shrunk by n/2 when positive (his continuity step),
    # zero when a margin is empty.
    margins = [table[0].sum(), table[1].sum(), table[:, 0].sum(), table[:, 1].sum()]
    if min(margins) == 0:
        return 0.0
    n = table.sum()
    cross = float(table[0, 0] * table[1, 1] - table[0, 1] * table[1, 0])
    shrunk = max(cross - n / 2, 0.0) if cross >= 0 else cross
    return shrunk / math.sqrt(float(np.prod(margins, dtype=float)))


def _check_confidence(confidence: float) -> None:
    if not 0 < confidence < 1:
        raise ValueError(f"confidence = {confidence}: must lie in (0, 1)")
