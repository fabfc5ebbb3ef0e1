"""The shared group bootstrap and rate helpers of rsn.stats on cases with known answers."""

import numpy as np
import pytest

from rsn.stats import (
    bootstrap_indices,
    bootstrap_p,
    bootstrap_weights,
    low_high,
    paired_bootstrap,
    percentile_interval,
    ratio,
)


def test_percentile_interval_of_a_known_array():
    # 0..100: the q-quantile (linear interpolation) of 101 evenly spaced values is 100 q.
    values = np.arange(101.0)
    assert percentile_interval(values, confidence=0.9) == pytest.approx((5.0, 95.0))
    assert percentile_interval(values, confidence=0.5) == (25.0, 75.0)
    # Between order statistics: 0..3 at 0.5 is the 0.25 and 0.75 quantiles, 0.75 and 2.25.
    assert percentile_interval([3.0, 0.0, 2.0, 1.0], confidence=0.5) == (0.75, 2.25)


def test_percentile_interval_of_a_constant_has_zero_width_and_nan_propagates():
    assert percentile_interval(np.full(7, 0.25)) == (0.25, 0.25)
    low, high = percentile_interval([0.1, np.nan, 0.3])
    assert np.isnan(low) and np.isnan(high)


def test_percentile_interval_refuses_bad_input():
    with pytest.raises(ValueError, match="non-empty"):
        percentile_interval([])
    with pytest.raises(ValueError, match="must lie in"):
        percentile_interval([1.0, 2.0], confidence=1.0)


def test_weights_draw_every_group_count_times_and_seeds_reproduce():
    weights = bootstrap_weights(5, resamples=400, rng=3)
    assert weights.shape == (400, 5) and weights.dtype == np.int64
    assert (weights.sum(axis=1) == 5).all()
    np.testing.assert_array_equal(weights, bootstrap_weights(5, resamples=400, rng=3))
    assert not np.array_equal(weights, bootstrap_weights(5, resamples=400, rng=4))
    # A generator is drawn from: the same seed as a generator gives the same draws.
    np.testing.assert_array_equal(
        weights, bootstrap_weights(5, resamples=400, rng=np.random.default_rng(3))
    )
    # Every group is equally likely: each is drawn once per resample on average.
    assert weights.mean(axis=0) == pytest.approx(np.ones(5), abs=0.15)


def test_indices_draw_groups_in_range_and_seeds_reproduce():
    draws = bootstrap_indices(4, resamples=300, rng=7)
    assert draws.shape == (300, 4) and draws.min() >= 0 and draws.max() <= 3
    np.testing.assert_array_equal(draws, bootstrap_indices(4, resamples=300, rng=7))
    assert set(np.unique(draws)) == {0, 1, 2, 3}


def test_one_group_is_drawn_every_time():
    np.testing.assert_array_equal(bootstrap_weights(1, resamples=3, rng=0), [[1], [1], [1]])
    np.testing.assert_array_equal(bootstrap_indices(1, resamples=2, rng=0), [[0], [0]])


@pytest.mark.parametrize("draw", [bootstrap_weights, bootstrap_indices])
def test_resampling_refuses_no_groups_or_no_resamples(draw):
    with pytest.raises(ValueError, match="at least one group"):
        draw(0, resamples=10, rng=0)
    with pytest.raises(ValueError, match="resamples = 0"):
        draw(3, resamples=0, rng=0)


def test_identical_groups_give_a_zero_width_interval():
    # Every group has the same accuracy 0.75: every resample's pooled accuracy is 0.75.
    hits, sizes = np.full(6, 3.0), np.full(6, 4.0)
    weights = bootstrap_weights(6, resamples=500, rng=1)
    accuracy = (weights @ hits) / (weights @ sizes)
    assert percentile_interval(accuracy) == (0.75, 0.75)


def test_bootstrap_p_of_a_difference():
    # Always positive: no resample at or below 0, the smallest p R resamples can give.
    assert bootstrap_p(np.full(99, 0.2)) == 1 / 100
    # Never positive (zero counts as "not better"): p = 1.
    assert bootstrap_p(np.zeros(99)) == 1.0
    # 3 of 9 at or below 0: (1 + 3) / (1 + 9).
    assert bootstrap_p([-1, 0, 0.0, 1, 2, 3, 4, 5, 6]) == 0.4
    with pytest.raises(ValueError, match="non-empty"):
        bootstrap_p([])


def test_paired_bootstrap_is_the_interval_and_p_of_the_difference():
    first = np.array([0.5, 0.6, 0.7, 0.8, 0.9])
    bounds, p = paired_bootstrap(first, first - 0.25, confidence=0.5)
    assert bounds == pytest.approx((0.25, 0.25)) and p == 1 / 6
    same_bounds, same_p = paired_bootstrap(first, first)
    assert same_bounds == (0.0, 0.0) and same_p == 1.0
    with pytest.raises(ValueError, match="same resamples"):
        paired_bootstrap(first, first[:3])


def test_ratio_is_none_without_a_denominator():
    assert ratio(1, 4) == 0.25 and isinstance(ratio(np.int64(1), np.int64(4)), float)
    assert ratio(0, 0) is None and ratio(3, 0) is None
    # In a float array (the tray's bootstrap samples) an undefined rate reads as NaN.
    assert np.isnan(np.array([ratio(1, 0)], dtype=float)).all()
    with pytest.raises(ValueError, match="count"):
        ratio(1, -2)


def test_low_high():
    assert low_high((0.1, 0.4)) == {"low": 0.1, "high": 0.4}
    assert low_high(None) is None
