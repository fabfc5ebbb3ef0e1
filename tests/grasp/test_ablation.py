"""The realism ablation's table on synthetic trial tables with known pairings."""

import pandas as pd
import pytest
from scipy import stats

from rsn.grasp.analysis.ablation import ablation, main, markdown

SCENES = 40


def _trials(olg_successes: int, rg_successes: int) -> pd.DataFrame:
    """A rig trial table: 40 powered scenes of one type, OLG succeeding on the first
    `olg_successes` scenes and RG on the first `rg_successes`, plus paper-study rows that
    must be ignored."""
    rows = []
    for protocol, successes in (("olg", olg_successes), ("rg", rg_successes)):
        for scene in range(SCENES):
            picked = scene < successes
            rows.append(
                {
                    "study": "powered",
                    "protocol": protocol,
                    "instrument": "scissors",
                    "scene": scene,
                    "batch": scene % 4,
                    "added_angle_deg": 0.0,
                    "n_picked": int(picked),
                    "true_pose": "flat",
                    "misalignment_deg": 3.0,
                    "failure": "" if picked else "weak_hold",
                }
            )
        rows.append({**rows[-1], "study": "paper", "n_picked": 0, "failure": "no_contact"})
    return pd.DataFrame(rows)


def test_each_arm_is_paired_within_and_against_the_first():
    table = ablation({"ideal": _trials(30, 36), "kinect": _trials(20, 36)})

    assert table["ideal"]["n"] == SCENES
    assert table["ideal"]["olg"]["rate"] == pytest.approx(0.75)
    assert table["kinect"]["olg"]["rate"] == pytest.approx(0.5)
    assert table["kinect"]["rg_minus_olg"] == pytest.approx(0.4)
    # RG succeeds on all 16 scenes OLG fails and never the other way: P(B >= 16), B ~ Bin(16, 1/2).
    assert table["kinect"]["mcnemar_p"] == pytest.approx(0.5**16)

    olg_change = table["kinect"]["against_first"]["olg"]
    assert olg_change["difference"] == pytest.approx(-0.25)
    assert olg_change["ci"]["low"] < -0.25 < olg_change["ci"]["high"] < 0
    # the first arm alone succeeds on 10 scenes: one-sided exact McNemar that it does better
    assert olg_change["mcnemar_p"] == pytest.approx(stats.binomtest(10, 10, 0.5, "greater").pvalue)
    rg_change = table["kinect"]["against_first"]["rg"]
    assert rg_change["difference"] == 0 and rg_change["mcnemar_p"] == 1.0
    assert "against_first" not in table["ideal"]


def test_markdown_has_one_row_per_arm():
    text = markdown(ablation({"ideal": _trials(30, 36), "kinect": _trials(20, 36)}))
    lines = text.splitlines()
    assert len(lines) == 4
    assert lines[2].startswith("| ideal | 40 | 0.750 [")
    assert "-0.250 [" in lines[3]


def test_a_table_without_the_powered_study_is_named():
    paper_only = _trials(30, 36).assign(study="paper")
    with pytest.raises(ValueError, match="arm 'kinect': no powered-study trials"):
        ablation({"kinect": paper_only})
    with pytest.raises(ValueError, match="arm 'kinect': the trial table has no true_pose"):
        ablation({"kinect": _trials(30, 36).drop(columns="true_pose")})


def test_the_command_reads_csvs_and_writes_json(tmp_path, capsys):
    for name, olg in (("ideal", 30), ("kinect", 20)):
        _trials(olg, 36).to_csv(tmp_path / f"{name}.csv", index=False)
    out = tmp_path / "ablation.json"
    main(
        [f"ideal={tmp_path / 'ideal.csv'}", f"kinect={tmp_path / 'kinect.csv'}", "--out", str(out)]
    )
    assert "| kinect | 40 | 0.500 [" in capsys.readouterr().out
    assert pd.read_json(out)["kinect"]["olg"]["rate"] == pytest.approx(0.5)
    with pytest.raises(SystemExit):
        main([f"missing={tmp_path / 'nope.csv'}"])
