"""Group-bootstrap intervals of accuracies and paired differences; perturbations."""

import numpy as np
import pytest

from rsn.recognition.bootstrap import (
    accuracy_interval,
    group_weights,
    paired_difference,
    resampled_accuracy,
)
from rsn.recognition.perturb import KINDS, perturb


def test_weights_draw_whole_groups():
    groups = np.repeat([3, 7, 9, 11], 5)
    weights = group_weights(groups, resamples=50, seed=0)
    assert weights.shape == (50, 4) and (weights.sum(axis=1) == 4).all()
    np.testing.assert_array_equal(weights, group_weights(groups, resamples=50, seed=0))


def test_accuracy_of_one_group_weighted_twice():
    groups = np.array([0, 0, 1, 1, 1, 1])
    correct = np.array([1, 1, 0, 0, 0, 1], bool)
    weights = np.array([[2, 0], [1, 1], [0, 2]])
    np.testing.assert_allclose(resampled_accuracy(correct, groups, weights), [1.0, 0.5, 0.25])


def test_interval_widens_with_fewer_groups_and_holds_the_truth():
    rng = np.random.default_rng(1)
    widths = []
    for n_groups in (10, 100):
        groups = np.repeat(np.arange(n_groups), 32)
        # Correctness shared within a group (one photograph): the groups are the samples.
        correct = np.repeat(rng.random(n_groups) < 0.9, 32)
        ci = accuracy_interval(correct, groups, group_weights(groups, resamples=2000, seed=2))
        low, high = ci["low"], ci["high"]
        assert low <= correct.mean() <= high
        widths.append(high - low)
    assert widths[0] > 2 * widths[1]


def test_paired_difference_is_significant_only_when_it_is():
    groups = np.repeat(np.arange(40), 8)
    base = np.repeat(np.arange(40) >= 12, 8)  # 12 groups wrong
    better = np.repeat(np.arange(40) >= 4, 8)  # 8 of them fixed, none broken
    weights = group_weights(groups, resamples=2000, seed=4)
    result = paired_difference(better, base, groups, weights)
    assert result["difference"] > 0 and result["ci"]["low"] > 0 and result["p"] < 0.01
    same = paired_difference(base, base, groups, weights)
    assert same["difference"] == 0 and same["p"] == 1.0


def test_perturbations_keep_the_image_type_and_refuse_bad_strengths():
    image = np.random.default_rng(0).integers(0, 255, (60, 80, 3), dtype=np.uint8)
    strengths = {
        "pad_replicate": 10, "pad_flat": 10, "translate": 5, "crop": 5, "zoom_out": 0.8,
        "zoom_in": 1.2, "brightness": 0.7, "gamma": 1.5, "blur": 2.0, "jpeg": 30, "noise": 8,
        "shadow_hard": 0.4, "shadow_soft": 0.4, "gradient": 0.4, "specular": 0.6,
        "colour_temp": 0.1,
    }  # fmt: skip
    assert set(strengths) == set(KINDS)
    shapes = {}
    for kind, strength in strengths.items():
        out = perturb(image, kind, strength, seed=1)
        assert out.dtype == np.uint8 and out.ndim == 3
        shapes[kind] = out.shape[:2]
    assert shapes["pad_flat"] == (80, 100) and shapes["crop"] == (55, 75)
    assert shapes["zoom_out"] == (48, 64) and shapes["translate"] == (60, 80)
    np.testing.assert_array_equal(
        perturb(image, "noise", 8, seed=1), perturb(image, "noise", 8, seed=1)
    )
    with pytest.raises(ValueError, match="zoom_out takes factors < 1"):
        perturb(image, "zoom_out", 1.2, seed=0)
    with pytest.raises(ValueError, match="unknown perturbation"):
        perturb(image, "rain", 1, seed=0)
    with pytest.raises(ValueError, match="does not fit"):
        perturb(image, "crop", 40, seed=0)
