"""Group-bootstrap intervals for recognition accuracies and paired differences of accuracies.

The unit of resampling is the cross-validation group (an original with all its augmented
variants): the 32 variants of one original are one photograph of one instrument, not 32
independent samples. A resample draws groups with replacement and keeps every image of a drawn
group (:func:`rsn.stats.bootstrap_weights`); its accuracy is the drawn groups' correct
predictions over their images. Paired differences (A - B) use the same drawn groups for both,
so their interval is that of the difference on the same images. Intervals are percentile
intervals; each difference also carries the one-sided bootstrap p-value of "A is better than
B" (:func:`rsn.stats.paired_bootstrap`).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from rsn.stats import bootstrap_weights, low_high, paired_bootstrap, percentile_interval


def group_weights(groups: np.ndarray, *, resamples: int, seed: int) -> np.ndarray:
    """``(resamples, G)`` int64: how often each of the `G` distinct groups is drawn.

    Parameters
    ----------
    groups : (N,) int
        Group of each image (order of the columns: ``np.unique(groups)``, as
        :func:`resampled_accuracy` reads them).
    resamples : int, keyword-only
    seed : int, keyword-only
    """
    return bootstrap_weights(len(np.unique(groups)), resamples=resamples, rng=seed)


def resampled_accuracy(correct: np.ndarray, groups: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """``(resamples,)`` accuracy of the boolean `correct` ``(N,)`` under each row of `weights`."""
    _, position = np.unique(groups, return_inverse=True)
    hits = np.bincount(position, weights=np.asarray(correct, np.float64))
    sizes = np.bincount(position).astype(np.float64)
    return (weights @ hits) / (weights @ sizes)


def accuracy_interval(
    correct: np.ndarray, groups: np.ndarray, weights: np.ndarray
) -> dict[str, float]:
    """The 95 % percentile interval ``{"low", "high"}`` of the accuracy of `correct` ``(N,)``."""
    return low_high(percentile_interval(resampled_accuracy(correct, groups, weights)))


def paired_difference(
    correct_a: np.ndarray, correct_b: np.ndarray, groups: np.ndarray, weights: np.ndarray
) -> dict[str, float | dict[str, float]]:
    """Accuracy of A minus that of B on the same images, with its 95 % interval and one-sided p.

    Returns
    -------
    dict
        ``difference`` (pooled), ``ci`` ``{low, high}`` and ``p`` (of A > B).
    """
    bounds, p = paired_bootstrap(
        resampled_accuracy(correct_a, groups, weights),
        resampled_accuracy(correct_b, groups, weights),
    )
    return {
        "difference": float(np.mean(correct_a) - np.mean(correct_b)),
        "ci": low_high(bounds),
        "p": p,
    }


def accuracy_intervals(
    correct: Mapping[str, Mapping[str, np.ndarray]], groups: np.ndarray, weights: np.ndarray
) -> dict[str, dict[str, dict[str, float]]]:
    """``{feature: {classifier: {low, high}}}``: the interval of each boolean
    ``correct[feature][classifier]`` ``(N,)``."""
    return {
        feature: {
            name: accuracy_interval(hits, groups, weights) for name, hits in by_classifier.items()
        }
        for feature, by_classifier in correct.items()
    }
