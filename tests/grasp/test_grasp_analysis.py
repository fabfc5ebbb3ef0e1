import pandas as pd
import pytest
from scipy import stats

from rsn.grasp.analysis import paired_t_test, protocol_rates, summarise


def _trace(trial: str, protocol: str, instrument: str, picked: int) -> pd.DataFrame:
    return pd.DataFrame(
        {
            "trial": [trial],
            "protocol": [protocol],
            "instrument": [instrument],
            "pose": ["flat"],
            "n_picked": [picked],
        }
    )


def test_rates_follow_the_papers_definitions():
    # RG: 3 of 4 succeed, one of those 3 with two instruments (false alarm = 1/3 of successes).
    outcomes = {"rg": [1, 2, 0, 1], "olg": [0, 1, 0, 0]}
    traces = [
        _trace(f"{p}_{k}", p, "scalpel" if k < 2 else "hemostat", n)
        for p, values in outcomes.items()
        for k, n in enumerate(values)
    ]
    rates = protocol_rates(summarise(traces))
    assert rates["rg"]["success_rate"] == 0.75
    assert rates["rg"]["false_alarm_rate"] == pytest.approx(1 / 3)
    assert rates["rg"]["false_alarms_per_trial"] == 0.25
    assert rates["olg"]["false_alarm_rate"] == 0.0
    assert rates["rg"]["per_instrument"]["scalpel"]["success_rate"] == 1.0
    assert rates["rg"]["per_instrument"]["scalpel"]["false_alarm_rate"] == 0.5
    assert rates["olg"]["per_instrument"]["hemostat"]["success_rate"] == 0.0


def test_paired_t_test_is_one_tailed_rg_greater():
    rg = [0.9, 1.0, 0.8, 1.0, 0.9]
    olg = [0.6, 0.7, 0.8, 0.5, 0.6]
    names = ["a", "b", "c", "d", "e"]
    rates = {
        p: {"per_instrument": {n: {"success_rate": v} for n, v in zip(names, values, strict=True)}}
        for p, values in (("rg", rg), ("olg", olg))
    }
    expected = stats.ttest_rel(rg, olg).pvalue / 2  # mean difference > 0: half the two-tailed p
    assert paired_t_test(rates) == pytest.approx(expected)
    swapped = {"rg": rates["olg"], "olg": rates["rg"]}
    assert paired_t_test(swapped) == pytest.approx(1 - expected)
    equal = {"rg": rates["rg"], "olg": rates["rg"]}
    assert paired_t_test(equal) is None


def test_duplicate_trial_ids_are_an_error():
    with pytest.raises(ValueError, match=r"\['x'\] appear in more than one file"):
        summarise([_trace("x", "rg", "scalpel", 1), _trace("x", "rg", "scalpel", 0)])
