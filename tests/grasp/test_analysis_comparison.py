"""RG against OLG on paired scenes, protocol summaries and the sensitivity curve: known answers."""

import functools
import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats
from trace_factory import study_trace

from rsn.grasp.analysis.comparison import (
    dose_response,
    paired_comparison,
    per_type_p,
    sensitivity_curve,
)
from rsn.grasp.analysis.outcomes import trial_outcomes
from rsn.grasp.analysis.protocol_summary import per_instrument_table, protocol_summary
from rsn.stats import paired_difference_interval, wilson_interval

TYPES = ("retractor", "scalpel", "babcock", "scissors", "hemostat")


def _picked(protocol: str, instrument: str, scene: int) -> int:
    # Per type: scenes 0-5 both protocols succeed, 6-8 only RG, 9 neither. Scene 0 lifts two
    # instruments for RG on the scalpel and the hemostat, and for OLG on the scalpel.
    if scene == 0 and (
        instrument in ("scalpel", "hemostat") if protocol == "rg" else instrument == "scalpel"
    ):
        return 2
    return int(scene <= 5 or (protocol == "rg" and scene <= 8))


def _outcomes(study: str = "powered"):
    return _built(study).copy()


@functools.cache
def _built(study: str):
    frames = [
        study_trace(
            study,
            protocol,
            instrument,
            scene,
            _picked(protocol, instrument, scene),
            batch=scene // 5,
            misalignment_deg=(1.0 if protocol == "rg" else 4.0) * (1 + (scene >= 5)),
            pose="standing" if scene >= 5 else "flat",
        )
        for protocol in ("rg", "olg")
        for instrument in TYPES
        for scene in range(10)
    ]
    return trial_outcomes([f for _, f in frames], [f"{stem}.csv" for stem, _ in frames])


def test_paired_comparison_counts_rates_and_tests():
    headline, detail = paired_comparison(_outcomes())
    assert headline["n_per_protocol"] == 50 and detail["unpaired"] == 0
    success = headline["success"]
    assert success["rg"]["count"] == 45 and success["olg"]["count"] == 30
    assert success["rg"]["rate"] == 0.9 and success["olg"]["rate"] == 0.6
    low, high = wilson_interval(45, 50)
    assert success["rg"]["ci"] == pytest.approx({"low": low, "high": high})
    assert success["rg_minus_olg"] == pytest.approx(0.3)
    expected = paired_difference_interval([[30, 15], [0, 5]])
    assert (success["rg_minus_olg_ci"]["low"], success["rg_minus_olg_ci"]["high"]) == expected
    # 15 discordant pairs, all for RG: p = 2^-15.
    assert headline["mcnemar_p"] == pytest.approx(2.0**-15)
    # Every type differs by the same 0.3: the t-test's defined limit.
    assert headline["t_test_p"] == 0.0


def test_false_alarms_per_trial_per_success_and_the_scalpels_share():
    alarms = paired_comparison(_outcomes())[0]["false_alarms"]
    assert alarms["rg"]["count"] == 2 and alarms["olg"]["count"] == 1
    assert alarms["rg"]["per_trial"] == pytest.approx(2 / 50)
    assert alarms["rg"]["per_success"] == pytest.approx(2 / 45)
    assert alarms["olg"]["per_success"] == pytest.approx(1 / 30)
    assert alarms["rg"]["per_success_ci"]["low"] == pytest.approx(wilson_interval(2, 45)[0])
    assert alarms["rg_minus_olg"] == pytest.approx(1 / 50)
    assert alarms["mcnemar_p"] == pytest.approx(0.5)  # one discordant pair (the hemostat)
    assert alarms["total"] == 3 and alarms["scalpel_share"] == pytest.approx(2 / 3)
    assert alarms["scalpel_share_ci"]["high"] == pytest.approx(wilson_interval(2, 3)[1])


def test_batch_spread_and_misalignment_per_pose():
    headline, detail = paired_comparison(_outcomes())
    spread = headline["batch_spread"]
    # Batch 0 (scenes 0-4): both always succeed; batch 1: RG 4/5, OLG 1/5.
    assert spread["batches"] == 2 and spread["rg_minus_olg_range"] == pytest.approx(0.6)
    assert spread["rg_minus_olg_std"] == pytest.approx(math.sqrt(0.18))
    assert [b["rg_minus_olg"] for b in detail["per_batch"]] == pytest.approx([0.0, 0.6])
    rg = headline["misalignment_deg"]["rg"]
    assert rg["n"] == 50 and rg["median"] == pytest.approx(1.5) and rg["p90"] == 2.0
    assert rg["per_pose"]["flat"]["median"] == 1.0 and rg["per_pose"]["standing"]["median"] == 2.0
    assert headline["misalignment_deg"]["olg"]["per_pose"]["standing"]["p90"] == 8.0
    assert headline["failures"]["rg"]["weak_hold"] == 5
    assert headline["failures"]["olg"]["weak_hold"] == 20
    assert detail["per_instrument"]["scalpel"] == {"rg": 0.9, "olg": 0.6}


def test_an_unpaired_scene_is_left_out_and_counted():
    outcomes = _outcomes()
    drop = outcomes[(outcomes["protocol"] == "olg") & (outcomes["scene"] == 9)].index
    headline, detail = paired_comparison(outcomes.drop(index=drop))
    assert headline["n_per_protocol"] == 45 and detail["unpaired"] == 5
    assert headline["success"]["rg"]["count"] == 45


def test_protocol_summary_follows_the_papers_definitions():
    outcomes = _outcomes("paper")
    rg = protocol_summary(outcomes[outcomes["protocol"] == "rg"])
    assert rg["trials"] == 50 and rg["successes"] == 45 and rg["false_alarms"] == 2
    assert rg["success_rate"] == 0.9 and rg["false_alarm_rate"] == pytest.approx(2 / 45)
    assert rg["false_alarms_per_trial"] == pytest.approx(0.04)
    assert rg["false_alarm_ci"]["low"] == pytest.approx(wilson_interval(2, 45)[0])
    assert rg["per_instrument"]["scalpel"]["success_rate"] == 0.9
    assert rg["per_instrument"]["scalpel"]["false_alarm_rate"] == pytest.approx(1 / 9)
    assert rg["misalignment_deg"]["per_pose"]["flat"]["median"] == 1.0
    assert rg["failures"] == {
        "no_contact": 0,
        "weak_hold": 5,
        "lost_in_lift": 0,
        "lost_in_transfer": 0,
        "knocked_off": 0,
    }
    table = per_instrument_table(outcomes).set_index(["instrument", "protocol"])
    assert table.loc[("hemostat", "olg"), "success_rate"] == 0.6
    assert table.loc[("hemostat", "olg"), "success_low"] == pytest.approx(wilson_interval(6, 10)[0])


def test_sensitivity_curve_per_added_angle():
    frames = [
        study_trace(
            "sensitivity",
            protocol,
            "babcock",
            scene,
            int(scene < 10 - angle // (3 if protocol == "olg" else 5)),
            added_angle_deg=float(angle),
        )
        for angle in (0, 15, 3)
        for protocol in ("rg", "olg")
        for scene in range(10)
    ]
    outcomes = trial_outcomes([f for _, f in frames], [f"{stem}.csv" for stem, _ in frames])
    curve = sensitivity_curve(outcomes)
    assert [level["added_angle_deg"] for level in curve] == [0.0, 3.0, 15.0]
    assert [level["n_per_protocol"] for level in curve] == [10, 10, 10]
    # 15 deg: RG loses 15 // 5 = 3 scenes, OLG 15 // 3 = 5.
    assert curve[2]["rg"]["rate"] == 0.7 and curve[2]["olg"]["rate"] == 0.5
    assert curve[2]["rg"]["ci"]["low"] == pytest.approx(wilson_interval(7, 10)[0])
    assert curve[2]["mcnemar_p"] == pytest.approx(0.25)
    assert curve[0]["rg_minus_olg"] == 0.0 and curve[0]["mcnemar_p"] == 1.0


def test_the_papers_t_test_uses_every_trial_not_only_the_pairs():
    outcomes = _outcomes("paper")
    assert per_type_p(outcomes) == 0.0  # +0.3 on every type
    drop = outcomes.index[(outcomes["trial"] == "paper_rg_scalpel_006")]
    fewer = outcomes.drop(index=drop)  # RG scalpel: 8 of 9
    rg = [0.9, 0.9, 0.9, 8 / 9, 0.9]  # babcock, hemostat, retractor, scalpel, scissors
    olg = [0.6] * 5
    expected = stats.ttest_rel(rg, olg, alternative="greater").pvalue
    assert per_type_p(fewer) == pytest.approx(expected)
    assert per_type_p(outcomes[outcomes["protocol"] == "rg"]) is None


def _dose_rows(intercepts: dict, slope: float, scenes: int) -> pd.DataFrame:
    # Trials whose success follows a known logistic curve per protocol, paired by scene.
    stream = np.random.default_rng(7)
    rows = []
    for angle in (0.0, 3.0, 6.0, 9.0, 12.0, 15.0):
        for scene in range(scenes):
            for protocol, intercept in intercepts.items():
                rate = 1 / (1 + np.exp(-(intercept + slope * angle)))
                rows.append(
                    {
                        "study": "sensitivity",
                        "instrument": "babcock",
                        "added_angle_deg": angle,
                        "scene": scene,
                        "protocol": protocol,
                        "success": bool(stream.random() < rate),
                        "false_alarm": False,
                        "batch": 0,
                    }
                )
    return pd.DataFrame(rows)


def test_dose_response_recovers_a_known_logistic_curve_and_its_crossing():
    rows = _dose_rows({"olg": 3.0, "rg": 4.0}, -0.3, scenes=400)
    dose = dose_response(rows, target_rate=0.64, confidence=0.95, resamples=200, seed=0)
    assert dose["olg"]["slope"] == pytest.approx(-0.3, abs=0.05)
    assert dose["olg"]["intercept"] == pytest.approx(3.0, abs=0.3)
    crossing = (np.log(0.64 / 0.36) - 3.0) / -0.3  # 8.1 degrees
    assert dose["olg_error_at_paper_rate"] == pytest.approx(crossing, abs=0.8)
    low, high = dose["olg_error_at_paper_rate_ci"]
    assert low < crossing < high and high - low < 3
    again = dose_response(rows, target_rate=0.64, confidence=0.95, resamples=200, seed=0)
    assert again == dose  # seeded


def test_dose_response_has_no_crossing_when_olg_does_not_fall():
    rows = _dose_rows({"olg": 3.0, "rg": 4.0}, 0.0, scenes=50)
    dose = dose_response(rows, target_rate=0.64, confidence=0.95, resamples=50, seed=0)
    assert dose["olg_error_at_paper_rate"] is None
    assert (
        dose_response(
            rows[rows["added_angle_deg"] == 0],
            target_rate=0.64,
            confidence=0.95,
            resamples=10,
            seed=0,
        )
        is None
    )
