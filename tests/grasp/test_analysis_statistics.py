"""The grasp statistics on cases with published or closed-form answers."""

import math

import numpy as np
import pytest
from scipy import stats

from rsn.stats import (
    mcnemar_p,
    paired_difference_interval,
    per_type_t_test,
    wilson_interval,
)


def _wilson_closed_form(k: int, n: int, z: float = stats.norm.ppf(0.975)) -> tuple[float, float]:
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return centre - half, centre + half


def test_wilson_interval_matches_newcombe_and_the_closed_form():
    # Newcombe (1998), "Two-sided confidence intervals for the single proportion", 81/263:
    # score interval 0.2553 to 0.3662.
    low, high = wilson_interval(81, 263)
    assert (round(low, 4), round(high, 4)) == (0.2553, 0.3662)
    for k, n in ((46, 50), (32, 50), (6, 46), (0, 10), (10, 10)):
        assert wilson_interval(k, n) == pytest.approx(_wilson_closed_form(k, n), abs=1e-12)
    assert wilson_interval(0, 10)[0] == pytest.approx(0.0, abs=1e-15)
    assert wilson_interval(10, 10)[1] == pytest.approx(1.0)
    assert wilson_interval(0, 0) is None
    wide, narrow = wilson_interval(46, 50), wilson_interval(46, 50, confidence=0.5)
    assert wide[0] < narrow[0] < 46 / 50 < narrow[1] < wide[1]


def test_wilson_interval_rejects_impossible_counts():
    with pytest.raises(ValueError, match="0 <= successes <= trials"):
        wilson_interval(5, 4)
    with pytest.raises(ValueError, match="confidence = 1.5"):
        wilson_interval(1, 4, confidence=1.5)


def test_mcnemar_is_the_one_sided_binomial_tail_of_the_discordant_pairs():
    # b = 9 pairs favour RG, c = 2 favour OLG: p = P(B >= 9), B ~ Binomial(11, 1/2).
    expected = sum(math.comb(11, k) for k in range(9, 12)) / 2**11
    assert mcnemar_p(9, 2) == pytest.approx(expected)
    assert mcnemar_p(2, 9) == pytest.approx(1 - sum(math.comb(11, k) for k in range(0, 2)) / 2**11)
    assert mcnemar_p(0, 0) == 1.0
    assert mcnemar_p(5, 0) == pytest.approx(1 / 32)
    with pytest.raises(ValueError, match="negative"):
        mcnemar_p(-1, 2)


def test_paired_difference_interval_matches_fagerland_et_al():
    # Fagerland, Lydersen & Laake, "Statistical Analysis of Contingency Tables", ch. 8 (Cavo
    # et al. 2012): Newcombe's square-and-add interval -0.0621 (-0.1186 to -0.0046).
    low, high = paired_difference_interval(np.array([[59, 6], [16, 80]]))
    assert (round(low, 4), round(high, 4)) == (-0.1186, -0.0046)
    # Mirrored table, mirrored interval; every pair concordant: a difference of exactly 0 inside.
    assert paired_difference_interval([[59, 16], [6, 80]]) == pytest.approx((-high, -low))
    low, high = paired_difference_interval([[30, 0], [0, 20]])
    assert low < 0 < high
    assert paired_difference_interval([[0, 50], [0, 0]])[1] == pytest.approx(1.0)
    assert paired_difference_interval([[0, 0], [0, 0]]) is None
    with pytest.raises(ValueError, match=r"\(2, 2\) table"):
        paired_difference_interval([1, 2, 3, 4])


def test_per_type_t_test_is_scipys_one_tailed_test():
    rg = [0.9, 1.0, 0.8, 1.0, 0.9]
    olg = [0.6, 0.7, 0.8, 0.5, 0.6]
    expected = stats.ttest_rel(rg, olg).pvalue / 2  # mean difference > 0: half the two-tailed p
    assert per_type_t_test(rg, olg) == pytest.approx(expected)
    assert per_type_t_test(olg, rg) == pytest.approx(1 - expected)


def test_per_type_t_test_is_defined_without_spread():
    # Every type differs by the same amount: the t statistic is +-infinite or 0/0.
    assert per_type_t_test([0.9, 0.8, 0.7], [0.8, 0.7, 0.6]) == 0.0
    assert per_type_t_test([0.8, 0.7, 0.6], [0.9, 0.8, 0.7]) == 1.0
    assert per_type_t_test([0.8, 0.7, 0.6], [0.8, 0.7, 0.6]) == 0.5
    assert per_type_t_test([0.9], [0.5]) is None
