"""Bootstrap intervals over originals for max F1 and AUC, and for paired differences.

The unit of resampling is the original image: the 8 rotations of one original are not
independent samples (they share instruments, layout and lighting), so a resample draws originals
with replacement and keeps every frame of a drawn original. Each method's operating points are
given per original as true and false positive pixel counts at a fixed list of thresholds (or
swept values); a resample's curve sums the drawn originals' counts, weighted by how often each
was drawn, and is scored exactly as the point estimate is (:func:`best_point`, :func:`pr_auc`).

Paired differences (method A - method B) use the same resampled originals for both methods, so
the interval reflects the spread of the difference on the same frames, not of each score alone.
Intervals are percentile intervals. Each difference also carries the one-sided bootstrap p-value
of "A is better than B" (:func:`rsn.stats.paired_bootstrap`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from rsn.segmentation.evaluation import best_point, curve_from_counts, pr_auc
from rsn.stats import bootstrap_weights, low_high, paired_bootstrap, percentile_interval


@dataclass(frozen=True)
class OriginalCounts:
    """One method's pixel counts per original.

    Attributes
    ----------
    threshold : (T,) float64
        The thresholds or swept values, the strictest first.
    true_pos, false_pos : (G, T) int64
        Per original (row) and threshold: the original's frames' true and false positives.
    positives, negatives : (G,) int64
        Positive and negative pixels of each original's evaluation region.
    """

    threshold: np.ndarray
    true_pos: np.ndarray
    false_pos: np.ndarray
    positives: np.ndarray
    negatives: np.ndarray

    def scores(self, weights: np.ndarray | None = None) -> tuple[float, float]:
        """``(max F1, AUC)`` of the originals summed with `weights` ``(G,)`` (1 each if None)."""
        if weights is None:
            weights = np.ones(len(self.positives), np.int64)
        curve = curve_from_counts(
            self.threshold,
            weights @ self.true_pos,
            weights @ self.false_pos,
            positives=int(weights @ self.positives),
            negatives=int(weights @ self.negatives),
        )
        return best_point(curve)["max_f1"], pr_auc(curve)


def bootstrap_intervals(
    methods: Mapping[str, OriginalCounts],
    pairs: list[tuple[str, str]],
    *,
    estimates: Mapping[str, tuple[float, float]],
    resamples: int,
    confidence: float,
    rng: np.random.Generator,
) -> tuple[dict[str, dict], dict[str, dict]]:
    """Percentile intervals of every method's max F1 and AUC, and of paired differences.

    Parameters
    ----------
    methods : mapping of str to OriginalCounts
        Every method's counts, rows in the same order of originals.
    pairs : list of (str, str)
        ``(a, b)``: the differences ``a - b`` wanted.
    estimates : mapping of str to (float, float), keyword-only
        Each method's point estimates ``(max F1, AUC)`` on all originals (from its exact curve,
        which may have more thresholds than its :class:`OriginalCounts`).
    resamples : int, keyword-only
        Bootstrap resamples (each draws as many originals as there are, with replacement).
    confidence : float, keyword-only
        E.g. 0.95.
    rng : numpy.random.Generator, keyword-only

    Returns
    -------
    per_method : dict
        ``{name: {"max_f1_ci": {"low", "high"}, "auc_ci": {"low", "high"}}}``.
    paired : dict
        ``{"a-b": {"max_f1": d, "max_f1_ci": {...}, "max_f1_p": p, "auc": d, "auc_ci": {...},
        "auc_p": p}}`` with the point differences ``d`` (from `estimates`) and one-sided p-values
        of ``a > b`` (module docstring).
    """
    originals = {len(counts.positives) for counts in methods.values()}
    if len(originals) != 1:
        raise ValueError(f"methods are counted on different numbers of originals: {originals}")
    if not 0 < confidence < 1:
        # Checked before the resamples are scored, the slow part.
        raise ValueError(f"segmentation.bootstrap: need 0 < confidence < 1, got {confidence}")
    weights = bootstrap_weights(originals.pop(), resamples=resamples, rng=rng)
    samples = {
        name: np.array([counts.scores(row) for row in weights]) for name, counts in methods.items()
    }

    def interval(values: np.ndarray) -> dict[str, float]:
        return low_high(percentile_interval(values, confidence=confidence))

    per_method = {
        name: {"max_f1_ci": interval(values[:, 0]), "auc_ci": interval(values[:, 1])}
        for name, values in samples.items()
    }
    paired = {}
    for first, second in pairs:
        point = np.subtract(estimates[first], estimates[second])
        entry = {}
        for column, score in enumerate(("max_f1", "auc")):
            bounds, p = paired_bootstrap(
                samples[first][:, column], samples[second][:, column], confidence=confidence
            )
            entry |= {score: float(point[column]), f"{score}_ci": low_high(bounds), f"{score}_p": p}
        paired[f"{first}-{second}"] = entry
    return per_method, paired
