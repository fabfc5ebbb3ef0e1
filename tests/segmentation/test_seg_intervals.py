"""Bootstrap intervals over originals, and per-original counts of binned scores."""

import numpy as np
import pytest

from rsn.seeding import rng
from rsn.segmentation.bootstrap import OriginalCounts, bootstrap_intervals
from rsn.segmentation.evaluation import best_point, curve_from_scores, pr_auc
from rsn.segmentation.fold_scores import _original_counts


def _counts(tp, fp, positives, negatives):
    tp, fp = np.asarray(tp), np.asarray(fp)
    return OriginalCounts(
        np.arange(tp.shape[1], 0, -1.0), tp, fp, np.asarray(positives), np.asarray(negatives)
    )


def test_scores_of_summed_originals():
    counts = _counts([[2, 4], [1, 4]], [[0, 2], [1, 3]], [4, 6], [10, 10])
    # Summed: tp [3, 8], fp [1, 5], 10 positives: F1 at point 1 is 2*8/(13 + 10).
    f1, auc = counts.scores()
    assert f1 == pytest.approx(max(2 * 3 / (4 + 10), 2 * 8 / (13 + 10)))
    weighted = counts.scores(np.array([2, 0]))  # the first original twice
    assert weighted[0] == pytest.approx(2 * 8 / (12 + 8))  # tp [4, 8], fp [0, 4], 8 positives
    assert 0 < auc <= 1


def test_identical_originals_give_a_point_interval_and_a_method_equals_itself():
    same = _counts([[3, 5]] * 6, [[1, 4]] * 6, [6] * 6, [20] * 6)
    point = same.scores()
    intervals, paired = bootstrap_intervals(
        {"a": same, "b": same},
        [("a", "b")],
        estimates={"a": point, "b": point},
        resamples=50,
        confidence=0.95,
        rng=rng(1, "test"),
    )
    assert intervals["a"]["max_f1_ci"] == pytest.approx({"low": point[0], "high": point[0]})
    assert paired["a-b"] == {
        "max_f1": 0.0,
        "max_f1_ci": {"low": 0.0, "high": 0.0},
        "max_f1_p": 1.0,  # every resampled difference is 0: no evidence that a beats b
        "auc": 0.0,
        "auc_ci": {"low": 0.0, "high": 0.0},
        "auc_p": 1.0,
    }


def test_intervals_cover_the_estimate_and_are_reproducible():
    generator = np.random.default_rng(0)
    positives = generator.integers(50, 100, 30)
    tp = np.minimum(positives[:, None], np.sort(generator.integers(0, 100, (30, 5)), axis=1))
    fp = np.sort(generator.integers(0, 60, (30, 5)), axis=1)
    counts = _counts(tp, fp, positives, np.full(30, 400))
    better = _counts(np.minimum(tp + 10, positives[:, None]), fp, positives, np.full(30, 400))

    def run(seed):
        return bootstrap_intervals(
            {"better": better, "base": counts},
            [("better", "base")],
            estimates={"better": better.scores(), "base": counts.scores()},
            resamples=300,
            confidence=0.9,
            rng=rng(seed, "test"),
        )

    intervals, paired = run(3)
    low, high = intervals["base"]["max_f1_ci"].values()
    assert low < counts.scores()[0] < high
    # Every original gains true positives: the paired difference is positive throughout.
    assert paired["better-base"]["max_f1_ci"]["low"] > 0
    assert paired["better-base"]["max_f1_p"] == pytest.approx(1 / 301)  # the smallest it can be
    assert run(3) == (intervals, paired) and run(4) != (intervals, paired)


def test_bad_bootstrap_settings_are_errors():
    counts = _counts([[1]], [[1]], [2], [2])
    other = _counts([[1], [1]], [[1], [1]], [2, 2], [2, 2])
    common = {"estimates": {}, "confidence": 0.95, "rng": rng(1)}
    with pytest.raises(ValueError, match="different numbers of originals"):
        bootstrap_intervals({"a": counts, "b": other}, [], resamples=10, **common)
    with pytest.raises(ValueError, match="resamples = 0"):
        bootstrap_intervals({"a": counts}, [], resamples=0, **common)
    with pytest.raises(ValueError, match="confidence < 1"):
        bootstrap_intervals({"a": counts}, [], resamples=10, **{**common, "confidence": 1.0})


def test_per_original_counts_sum_to_the_pooled_curve():
    generator = np.random.default_rng(5)
    folds, bins, frames = 3, 40, 12
    scores = np.c_[generator.normal(size=(folds, bins - 1)), np.full(folds, -np.inf)]
    positives = generator.integers(0, 20, (frames, bins))
    negatives = generator.integers(0, 20, (frames, bins))
    fold_of = np.arange(frames) % folds
    original_of = np.arange(frames) // 2 + 1  # two frames per original, in different folds
    pooled_pos = np.stack([positives[fold_of == f].sum(0) for f in range(folds)])
    pooled_neg = np.stack([negatives[fold_of == f].sum(0) for f in range(folds)])
    pooled = curve_from_scores(scores.ravel(), pooled_pos.ravel(), pooled_neg.ravel())
    counts = _original_counts(scores, positives, negatives, fold_of, original_of, pooled.threshold)
    original = OriginalCounts(
        counts["thresholds"],
        counts["original_tp"],
        counts["original_fp"],
        counts["original_positives"],
        counts["original_negatives"],
    )
    assert counts["originals"].tolist() == list(range(1, 7))
    f1, auc = original.scores()
    assert f1 == pytest.approx(best_point(pooled)["max_f1"]) and auc == pytest.approx(
        pr_auc(pooled)
    )
