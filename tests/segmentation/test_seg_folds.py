"""Grouped and ungrouped folds, and the baseline subset."""

import numpy as np
import pytest

from rsn.seeding import rng
from rsn.segmentation.folds import assign_folds, baseline_subset, example_samples

frame_originals = np.repeat(np.arange(1, 61), 8)


def test_grouped_folds_keep_every_original_in_one_fold():
    folds = assign_folds(frame_originals, folds=10, grouped=True, rng=rng(1, "f"))
    for group in np.unique(frame_originals):
        assert len(set(folds[frame_originals == group])) == 1
    assert np.bincount(folds).tolist() == [48] * 10


def test_ungrouped_folds_mix_rotations_and_are_balanced():
    folds = assign_folds(frame_originals, folds=10, grouped=False, rng=rng(1, "f"))
    assert np.bincount(folds).tolist() == [48] * 10
    spread = [len(set(folds[frame_originals == g])) for g in np.unique(frame_originals)]
    assert max(spread) > 1


def test_folds_are_deterministic_per_seed():
    def deal(seed):
        return assign_folds(frame_originals, folds=10, grouped=True, rng=rng(seed, "f"))

    assert np.array_equal(deal(5), deal(5))
    assert not np.array_equal(deal(5), deal(6))


def test_too_few_groups_is_an_error():
    with pytest.raises(ValueError, match="needs 10 originals"):
        assign_folds(np.repeat([1, 2, 3], 8), folds=10, grouped=True, rng=rng(1))


def test_baseline_subset_takes_per_group_frames():
    subset = baseline_subset(frame_originals, per_group=2, rng=rng(1, "b"))
    assert len(subset) == 120 and np.all(np.bincount(frame_originals[subset])[1:] == 2)
    assert len(baseline_subset(frame_originals, per_group=None, rng=rng(1))) == frame_originals.size
    picks = example_samples(subset, 4)
    assert len(picks) == 4 and set(picks) <= set(subset)
