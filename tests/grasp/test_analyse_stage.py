"""Stage grasp_analyse on its own dvc.yaml view, over synthetic traces with known outcomes."""

import json
import shutil
from pathlib import Path

import pandas as pd
import pytest
from trace_factory import sensing_bench, study_trace

from rsn.grasp import grasp_analyse
from rsn.report import tables
from rsn.report.claims import judge
from rsn.report.metrics import lookup, read_metrics
from rsn.stats import wilson_interval

SAMPLE = Path(__file__).parent / "data" / "sample_trace.csv"
TYPES = ("retractor", "scalpel", "babcock", "scissors", "hemostat")
FIGURES = ("fig8_trace.png", "fig13_success.png", "sensing_bench.png", "sensitivity.png")


def _write_traces(folder: Path) -> None:
    # Paper study: 4 scenes per type, RG succeeds on 4, OLG on 2 (+0.5 on every type); the
    # powered study: 6 scenes per type, RG 5, OLG 3, RG lifting two on scalpel scene 0.
    # Sensitivity: one type, 4 scenes per level, OLG loses one more scene per level.
    folder.mkdir(parents=True)
    trials = []
    for study, scenes, rg_wins, olg_wins in (("paper", 4, 4, 2), ("powered", 6, 5, 3)):
        for instrument in TYPES:
            for scene in range(scenes):
                for protocol, wins in (("rg", rg_wins), ("olg", olg_wins)):
                    picked = int(scene < wins)
                    if picked and protocol == "rg" and instrument == "scalpel" and scene == 0:
                        picked = 2
                    trials.append(
                        study_trace(
                            study, protocol, instrument, scene, picked, batch=scene % 2,
                            misalignment_deg=1.0 if protocol == "rg" else 5.0,
                        )
                    )  # fmt: skip
    for level, angle in enumerate((0.0, 5.0, 10.0)):
        for scene in range(4):
            for protocol, lost in (("rg", 0), ("olg", level)):
                trials.append(
                    study_trace(
                        "sensitivity", protocol, "babcock", scene, int(scene >= lost),
                        added_angle_deg=angle,
                    )
                )  # fmt: skip
    for stem, trace in trials:
        trace.to_csv(folder / f"{stem}.csv", index=False)
    # The rig's trial table: odd scenes are standing piles (the traces call every pile flat).
    table = pd.DataFrame({"trial": [stem for stem, _ in trials]})
    table["true_pose"] = ["standing" if int(t.split("_")[3]) % 2 else "flat" for t in table.trial]
    # Every press at 2 N but OLG's on scene 0 of each type, at 7 N (over the 6 N limit).
    table["study"], table["protocol"] = (
        table.trial.str.split("_").str[0],
        table.trial.str.split("_").str[1],
    )
    table["press_load_n"] = [
        7.0 if t.split("_")[1] == "olg" and int(t.split("_")[3]) == 0 else 2.0 for t in table.trial
    ]
    table.to_csv(folder.parent / "trials.csv", index=False)


@pytest.fixture(scope="module")
def rig_output(tmp_path_factory) -> dict[str, Path]:
    """What the rig's stages leave for grasp_analyse: traces, two sensing benches, sigma.json."""
    root = tmp_path_factory.mktemp("rig")
    _write_traces(root / "traces")
    for name, offset in (("bench.csv", 1.0), ("worse_bench.csv", 3.0)):
        sensing_bench(offset).to_csv(root / name, index=False)
    (root / "sigma.json").write_text(json.dumps({"sigma_ref": 0.02, "validation_accuracy": 0.9}))
    (root / "two_traces").mkdir()
    for protocol in ("rg", "olg"):
        stem, trace = study_trace("paper", protocol, "scalpel", 0, 1)
        trace.to_csv(root / "two_traces" / f"{stem}.csv", index=False)
    return {
        "trials": root / "trials.csv",
        "traces": root / "traces",
        "two_traces": root / "two_traces",
        "bench": root / "bench.csv",
        "sigma": root / "sigma.json",
    }


def _stage(stage_config, rig_output, *overrides):
    return stage_config(
        "grasp_analyse",
        f"paths.grasp_traces={rig_output['traces']}",
        f"paths.grasp_sensing_bench={rig_output['bench']}",
        f"paths.grasp_sigma={rig_output['sigma']}",
        f"paths.grasp_trials={rig_output['trials']}",
        *overrides,
    )


def test_metrics_figures_and_claims(stage_config, compose_config, rig_output):
    cfg = _stage(stage_config, rig_output)
    result = grasp_analyse.run(cfg)
    metrics = read_metrics(cfg.paths.grasp_metrics)
    # The paper study's rows keep their keys and gain intervals.
    rg = metrics["rg"]
    assert rg["trials"] == 20 and rg["success_rate"] == 1.0
    assert rg["success_ci"]["low"] == pytest.approx(wilson_interval(20, 20)[0])
    assert rg["false_alarm_rate"] == pytest.approx(1 / 20)
    assert rg["false_alarms_per_trial"] == pytest.approx(1 / 20)
    assert set(rg["per_instrument"]) == set(TYPES)
    assert rg["misalignment_deg"]["median"] == 1.0
    assert metrics["olg"]["failures"]["weak_hold"] == 10
    # +0.5 on every type: the t-test's defined limit; 10 discordant pairs, all for RG.
    assert metrics["p_value"] == 0.0 and metrics["mcnemar_p"] == pytest.approx(2.0**-10)
    assert metrics["rg_minus_olg"] == pytest.approx(0.5)
    assert metrics["false_alarm_share"]["share"] == 1.0
    assert metrics["sigma_ref"] == 0.02 and metrics["source"] == "sim"
    assert metrics["paper"]["success_rate"] == {"rg": 0.92, "olg": 0.64}
    assert metrics["figure8_trial"].startswith("paper_rg_")
    assert result["metrics"]["powered"]["n_per_protocol"] == 30
    # The powered study, the sensing bench and the sensitivity curve.
    powered = metrics["powered"]
    assert powered["n_per_protocol"] == 30
    assert powered["success"]["rg"]["rate"] == pytest.approx(25 / 30)
    assert powered["mcnemar_p"] == pytest.approx(2.0**-10)
    assert powered["false_alarms"]["scalpel_share"] == 1.0
    assert powered["batch_spread"]["batches"] == 2
    assert powered["misalignment_deg"]["olg"]["median"] == 5.0
    assert set(powered["misalignment_deg"]["rg"]["per_pose"]) == {"flat", "standing"}
    assert powered["misalignment_deg"]["rg"]["per_pose"]["standing"]["n"] == 15
    loads = metrics["press_load_n"]
    assert loads["olg"] == {"n": 30, "median": 2.0, "p90": 7.0, "max": 7.0, "over_limit": 5 / 30}
    assert loads["rg"]["over_limit"] == 0.0 and loads["rg"]["max"] == 2.0
    assert metrics["sensing"]["tilt_error_median_deg"] == pytest.approx(1.0)
    assert metrics["sensing"]["tilt_correlation"] == pytest.approx(1.0)
    curve = metrics["sensitivity"]
    assert [level["added_angle_deg"] for level in curve] == [0.0, 5.0, 10.0]
    assert [level["olg"]["rate"] for level in curve] == [1.0, 0.75, 0.5]
    details = json.loads((Path(cfg.paths.grasp_reports) / "details.json").read_text())
    assert len(details["powered"]["per_batch"]) == 2
    assert set(details["sensing_per_surface"]) == {"plate", "scalpel"}
    table = pd.read_csv(Path(cfg.paths.grasp_reports) / "per_instrument.csv")
    assert set(table["study"]) == {"paper", "powered"} and len(table) == 20
    for name in FIGURES:
        assert (Path(cfg.paths.grasp_figures) / name).stat().st_size > 10_000
    # The grasp claims' verdicts follow from these metrics by the rules.
    verdicts = _verdicts(compose_config, cfg.paths.grasp_metrics)
    assert verdicts["rg_beats_olg"] == "reproduced"  # McNemar p = 2^-10
    assert verdicts["rg_beats_olg_paper_protocol"] == "reproduced"  # t-test limit p = 0
    assert verdicts["correction_improves_contact"] == "reproduced"  # 1 deg against 5 deg
    assert verdicts["forces_measure_orientation"] == "reproduced"  # 1 deg error, r = 1
    assert verdicts["rg_more_false_alarms"] == "inconclusive"  # 1 against 0 of 30
    assert verdicts["olg_success_level"] == "inconclusive"  # 15/30: 0.64 inside, wide
    assert verdicts["scalpel_false_alarms"] == "inconclusive"  # 1 of 1: [0.21, 1]


def _verdicts(compose_config, metrics_path: str) -> dict[str, str]:
    claims = tables.load(compose_config(f"paths.grasp_metrics={metrics_path}"), "report_claims")[
        "claims"
    ]
    grasp = [c for c in claims if c.get("metrics") == metrics_path]
    read = lambda path, key: lookup(read_metrics(path), key)  # noqa: E731
    return {c["id"]: judge(c, read)["verdict"] for c in grasp}


def test_a_worse_bench_changes_the_sensing_verdict(stage_config, compose_config, rig_output):
    worse = rig_output["bench"].with_name("worse_bench.csv")
    cfg = _stage(
        stage_config,
        rig_output,
        f"paths.grasp_traces={rig_output['two_traces']}",
        f"paths.grasp_sensing_bench={worse}",
    )
    grasp_analyse.run(cfg)
    verdicts = _verdicts(compose_config, cfg.paths.grasp_metrics)
    assert verdicts["forces_measure_orientation"] == "not reproduced"


def test_analyse_replays_real_logs(stage_config, tmp_path):
    logs = tmp_path / "robot_logs"
    logs.mkdir()
    shutil.copy(SAMPLE, logs / "rg_scalpel_06.csv")
    cfg = stage_config("grasp_analyse", "grasp.source=logs", f"grasp.logs={logs}")
    metrics = grasp_analyse.run(cfg)["metrics"]
    assert metrics["rg"]["success_rate"] == 1.0 and metrics["p_value"] is None
    assert metrics["rg"]["failures"] == dict.fromkeys(metrics["rg"]["failures"], 0)
    assert metrics["powered"] is None and metrics["sensing"] is None
    assert metrics["mcnemar_p"] is None  # no OLG partner for the one RG pick
    with pytest.raises(ValueError, match="grasp.source = logs needs grasp.logs"):
        grasp_analyse.run(stage_config("grasp_analyse", "grasp.source=logs", "grasp.logs=null"))
    # The default folder (a DVC dependency) holds only its README until logs are put there.
    with pytest.raises(ValueError, match=r"logs/grasp: holds no \*\.csv trace files"):
        grasp_analyse.run(stage_config("grasp_analyse", "grasp.source=logs"))
