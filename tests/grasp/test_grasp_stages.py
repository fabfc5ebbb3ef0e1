"""The grasp stages end to end on tiny settings, each on its own dvc.yaml view, in tmp_path."""

import json
from pathlib import Path

import pandas as pd
import pytest

from rsn.grasp import grasp_calibrate_sigma as calibrate_sigma
from rsn.grasp import grasp_pose_figure as pose_figure
from rsn.grasp import grasp_sensing_bench as sensing_bench
from rsn.grasp import grasp_simulate as simulate
from rsn.grasp.analysis.outcomes import FAILURES
from rsn.imagestore import write_store


def test_simulate_without_sigma_is_a_clear_error(stage_config):
    with pytest.raises(ValueError, match="sigma.json: missing; run stage grasp_calibrate_sigma"):
        simulate.run(stage_config("grasp_simulate"))


@pytest.mark.slow  # five scenes, ~30 s of CPU; test_grasp_protocol has the fast paired one
def test_calibrate_sigma_then_simulate_paired_studies(stage_config, write_depth_model):
    sigma_cfg = stage_config("grasp_calibrate_sigma", "grasp.validation.scenes=4")
    write_depth_model(sigma_cfg)
    sigma = calibrate_sigma.run(sigma_cfg)
    assert sigma["metrics"]["scenes"] == 4 and sigma["metrics"]["sigma_ref"] > 0
    cfg = stage_config(
        "grasp_simulate",
        "grasp.trials_per_instrument=1",
        "grasp.studies.powered.scenes_per_type=1",
        "grasp.studies.sensitivity.scenes_per_type=1",
        "grasp.studies.sensitivity.added_angles_deg=[0]",
    )
    simulate.run(cfg)
    summary = json.loads(Path(cfg.paths.grasp_simulation).read_text())
    protocols = len(cfg.grasp.protocols)  # olg, rg, arg: 5 scenes each per study
    assert summary["trials_per_study"] == dict.fromkeys(
        ("paper", "powered", "sensitivity"), 5 * protocols
    )
    assert "n_jobs" not in summary and "scenes_wall_s" not in summary
    trials = pd.read_csv(cfg.paths.grasp_trials, keep_default_na=False)
    for column in ("study", "scene", "batch", "added_angle_deg", "misalignment_deg", "failure"):
        assert column in trials.columns
    assert set(trials["failure"]) <= {"", *FAILURES}
    # Paired: every scene of a study under every protocol; the paper row is powered's relabelled.
    assert (
        trials.groupby(["study", "instrument", "scene"])["protocol"].nunique() == protocols
    ).all()
    key = ["protocol", "instrument", "scene"]
    paper = trials[trials["study"] == "paper"].set_index(key)
    powered = trials[trials["study"] == "powered"].set_index(key)
    assert paper["n_picked"].equals(powered["n_picked"])
    names = sorted(p.name for p in Path(cfg.paths.grasp_traces).glob("*.csv"))
    assert len(names) == 3 * 5 * protocols and "powered_arg_scalpel_000.csv" in names
    assert "sensitivity_olg_hemostat_000_a0.csv" in names


def test_sensing_bench_stage_writes_one_row_per_probe(stage_config):
    cfg = stage_config(
        "grasp_sensing_bench",
        "grasp.bench.plate_tilts_deg=[0,10]",
        "grasp.bench.azimuths=2",
        "grasp.bench.instrument_tilts_deg=[10]",
        "grasp.bench.instrument_azimuths=[0]",
    )
    metrics = sensing_bench.run(cfg)["metrics"]
    table = pd.read_csv(cfg.paths.grasp_sensing_bench)
    assert list(table.columns[:4]) == [
        "surface",
        "true_tilt_deg",
        "azimuth_deg",
        "estimated_tilt_deg",
    ]
    assert len(table) == 4 + 5 and metrics["probes"] == 9
    assert metrics["tilt_error_median_deg"] < 2.0


def test_pose_figure_on_a_real_frame(grasp_config, real_frame, tmp_path):
    cfg = grasp_config
    cfg.grasp.camera.model = "ideal"  # one sigma_ref: no validation scenes to re-run
    cfg.paths.grasp_pile_labels = str(tmp_path / "labels.csv")
    Path(cfg.paths.grasp_sigma).parent.mkdir(parents=True)
    Path(cfg.paths.grasp_sigma).write_text(json.dumps({"sigma_ref": 0.02}))
    meta = {"sample": 0, "original": 1, "angle": 0.0}
    write_store(
        cfg.paths.segmentation_set, [(meta, {k: real_frame[k] for k in ("color", "depth", "pile")})]
    )
    # Every pile of the frame labelled flat: the call is right where sigma_h <= sigma_ref.
    Path(cfg.paths.grasp_pile_labels).write_text(
        "original,pile,standing,certain\n" + "".join(f"1,{k},0,1\n" for k in range(1, 6))
    )
    metrics = pose_figure.run(cfg)["metrics"]
    assert metrics["piles"] == int(real_frame["pile"].max()) and metrics["frames"] == 1
    assert 0 <= metrics["called_standing_share"] <= 1
    assert (Path(cfg.paths.grasp_figures) / "fig6_pose.png").stat().st_size > 10_000
    sigma = pd.DataFrame(json.loads(Path(cfg.paths.grasp_pose).read_text())["per_pile"])
    flat = int((sigma["sigma_h"].iloc[:5] <= 0.02).sum())
    real = metrics["pose_real"]
    assert real["n"] == 5 and real["flat"] == 5 and real["auc"] is None and "ideal" in real
    assert real["ideal"]["accuracy"] == flat / 5 and real["ideal"]["sigma_ref"] == 0.02
    low, high = real["ideal"]["interval"].values()
    assert low <= flat / 5 <= high
