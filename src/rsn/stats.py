"""The project's statistics: rates, paired outcomes, means and group-bootstrap intervals.

Rates and paired outcomes (the grasping experiment):

* :func:`ratio`: a rate of two counts, None when it has no denominator.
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

The group bootstrap (recognition, segmentation, the tray study): samples that share a source
(the augmented variants of one original image, the rotations of one original, the attempts on
one tray) are not independent, so a resample draws whole groups with replacement.

* :func:`bootstrap_weights`: how often each group is drawn, per resample (for statistics that
  are weighted sums over groups); :func:`bootstrap_indices`: which groups are drawn (for
  statistics recomputed on the drawn groups).
* :func:`percentile_interval`: the percentile interval of the resampled statistic.
* :func:`bootstrap_p`: the one-sided bootstrap p that a difference is positive,
  ``(1 + #{resampled difference <= 0}) / (1 + resamples)`` (the +1s keep a finite number of
  resamples from claiming p = 0).
* :func:`paired_bootstrap`: both for a difference ``A - B`` resampled on the same groups.

Intervals are ``(low, high)`` tuples; :func:`low_high` writes one as the ``{"low", "high"}``
of the JSON metrics.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from scipy import stats

_SAME = 1e-12  # per-type differences closer than this are equal (floating-point rounding)


def ratio(numerator: float, denominator: float) -> float | None:
    """``numerator / denominator`` of two counts as a float; None when ``denominator == 0``.

    An empty denominator (no attempts, no successes) leaves the rate undefined, and JSON has no
    NaN: None is written as null (an array built with ``dtype=float`` reads it as NaN).

    Raises
    ------
    ValueError
        For a negative denominator (counts are never negative).
    """
    if denominator < 0:
        raise ValueError(f"ratio: the denominator is a count, got {denominator}")
    return float(numerator / denominator) if denominator else None


def low_high(bounds: tuple[float, float] | None) -> dict[str, float] | None:
    """The interval `bounds` ``(low, high)`` as ``{"low": low, "high": high}``; None stays None."""
    return None if bounds is None else {"low": bounds[0], "high": bounds[1]}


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


def bootstrap_weights(groups: int, *, resamples: int, rng: int | np.random.Generator) -> np.ndarray:
    """How often each of `groups` groups is drawn, in each of `resamples` resamples.

    Each resample draws `groups` groups with replacement (a multinomial of `groups` draws,
    each group equally likely).

    Parameters
    ----------
    groups : int
        Number of groups, at least 1.
    resamples : int, keyword-only
        Number of resamples, at least 1.
    rng : int or numpy.random.Generator, keyword-only
        A seed, or a generator (drawn from, so its state advances).

    Returns
    -------
    (resamples, groups) int64 ndarray
        Every row sums to `groups`.
    """
    _check_resampling(groups, resamples)
    return np.random.default_rng(rng).multinomial(
        groups, np.full(groups, 1.0 / groups), size=resamples
    )


def bootstrap_indices(groups: int, *, resamples: int, rng: int | np.random.Generator) -> np.ndarray:
    """The groups drawn (with replacement, `groups` per resample) in each of `resamples`.

    Parameters
    ----------
    groups : int
        Number of groups, at least 1.
    resamples : int, keyword-only
        Number of resamples, at least 1.
    rng : int or numpy.random.Generator, keyword-only
        A seed, or a generator (drawn from, so its state advances).

    Returns
    -------
    (resamples, groups) int64 ndarray
        Group indices in ``[0, groups)``.
    """
    _check_resampling(groups, resamples)
    return np.random.default_rng(rng).integers(0, groups, size=(resamples, groups))


def percentile_interval(values: np.ndarray, *, confidence: float = 0.95) -> tuple[float, float]:
    """The percentile interval of the resampled statistic `values`.

    Parameters
    ----------
    values : (R,) float array-like
        The statistic on each resample. A NaN makes both ends NaN: leave out resamples where
        the statistic is undefined first if they should not count.
    confidence : float, keyword-only
        Two-sided coverage, in (0, 1): the ends are the ``(1 - confidence) / 2`` and
        ``(1 + confidence) / 2`` quantiles (numpy's linear interpolation).

    Returns
    -------
    (low, high) : (float, float)
    """
    _check_confidence(confidence)
    values = np.asarray(values, float)
    if values.ndim != 1 or not len(values):
        raise ValueError(f"percentile_interval: need a non-empty (R,) array, got {values.shape}")
    tail = (1 - confidence) / 2
    low, high = np.quantile(values, [tail, 1 - tail])
    return float(low), float(high)


def bootstrap_p(differences: np.ndarray) -> float:
    """One-sided bootstrap p that a difference is positive (module docstring).

    Parameters
    ----------
    differences : (R,) float array-like
        The difference on each resample; NaN resamples count as positive (not ``<= 0``).

    Returns
    -------
    float
        ``(1 + #{differences <= 0}) / (1 + R)``, in ``[1 / (1 + R), 1]``.
    """
    differences = np.asarray(differences, float)
    if differences.ndim != 1 or not len(differences):
        raise ValueError(f"bootstrap_p: need a non-empty (R,) array, got {differences.shape}")
    return float((1 + np.count_nonzero(differences <= 0)) / (1 + len(differences)))


def paired_bootstrap(
    first: np.ndarray, second: np.ndarray, *, confidence: float = 0.95
) -> tuple[tuple[float, float], float]:
    """Interval and one-sided p of ``first - second``, both resampled on the same groups.

    Parameters
    ----------
    first, second : (R,) float array-like
        The two statistics on each of the same `R` resamples (row ``r`` of one
        :func:`bootstrap_weights` or :func:`bootstrap_indices` for both).
    confidence : float, keyword-only

    Returns
    -------
    interval : (float, float)
        :func:`percentile_interval` of the resampled differences.
    p : float
        :func:`bootstrap_p` of "first > second".
    """
    first, second = np.asarray(first, float), np.asarray(second, float)
    if first.shape != second.shape:
        raise ValueError(
            f"paired_bootstrap: need the same resamples for both, got {first.shape}, {second.shape}"
        )
    differences = first - second
    return percentile_interval(differences, confidence=confidence), bootstrap_p(differences)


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


def _check_resampling(groups: int, resamples: int) -> None:
    if groups < 1:
        raise ValueError(f"bootstrap: need at least one group to resample, got {groups}")
    if resamples < 1:
        raise ValueError(f"bootstrap: resamples = {resamples}, need at least one")
