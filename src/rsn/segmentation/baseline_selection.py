"""A baseline's candidate per outer fold, chosen on that fold's training frames only.

The baselines learn nothing from data, so their inner cross-validation reduces to scoring each
candidate on the outer fold's training frames (every frame outside the test fold, in the frame
set being compared): the candidate whose pooled PR curve there has the highest max F1 is used on
the fold's test frames. No test pixel takes part in the choice. Ties go to the candidate listed
first.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from rsn.segmentation.evaluation import PRCurve, best_point, curve_from_counts


def candidate_curve(counts: pd.DataFrame) -> PRCurve:
    """The pooled PR curve of one candidate's rows (columns ``point, param, tp, fp, fn``).

    Its thresholds are the point indices (the swept values may differ between candidates).
    """
    summed = counts.groupby("point", sort=True)[["tp", "fp", "fn"]].sum()
    positives = int(summed["tp"].iloc[0] + summed["fn"].iloc[0])
    pixels = int(counts.drop_duplicates("sample")["pixels"].sum())
    return curve_from_counts(
        summed.index.to_numpy(),
        summed["tp"].to_numpy(),
        summed["fp"].to_numpy(),
        positives=positives,
        negatives=pixels - positives,
    )


def select_candidates(counts: pd.DataFrame, fold_of: pd.Series, folds: int) -> pd.DataFrame:
    """The candidate of each outer fold.

    Parameters
    ----------
    counts : pandas.DataFrame
        :func:`rsn.segmentation.baseline_frames.baseline_frame_counts` rows of the compared
        frames.
    fold_of : pandas.Series
        Outer fold of each sample (index: sample).
    folds : int

    Returns
    -------
    pandas.DataFrame
        Columns ``fold, candidate, training_max_f1``, one row per fold.
    """
    candidates = list(dict.fromkeys(counts["candidate"]))
    sample_fold = counts["sample"].map(fold_of).to_numpy()
    rows = []
    for fold in range(folds):
        training = counts[sample_fold != fold]
        scores = [
            best_point(candidate_curve(training[training["candidate"] == name]))["max_f1"]
            for name in candidates
        ]
        best = int(np.argmax(scores))
        rows.append({"fold": fold, "candidate": candidates[best], "training_max_f1": scores[best]})
    return pd.DataFrame(rows)
