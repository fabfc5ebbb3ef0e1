"""Stage grasp_tray end to end on the smoke profile's trays, on its own dvc.yaml view."""

import json
from pathlib import Path

import pandas as pd
import pytest

from rsn.grasp import grasp_tray
from rsn.grasp.analysis.traces import PROTOCOLS
from rsn.grasp.analysis.tray_metrics import CAUSES
from rsn.grasp.figures.tray import REMAINING, SNAPSHOTS


def _sigma(cfg, write_depth_model) -> None:
    Path(cfg.paths.grasp_sigma).parent.mkdir(parents=True, exist_ok=True)
    Path(cfg.paths.grasp_sigma).write_text(json.dumps({"sigma_ref": 0.0082}))
    write_depth_model(cfg)


@pytest.mark.slow  # two trays x two protocols x 3 attempts in the rig, ~20 s of CPU
def test_tray_stage_clears_paired_trays_and_reports_every_protocol(stage_config, write_depth_model):
    cfg = stage_config(
        "grasp_tray", "grasp.tray.protocols=[olg,rg]", "grasp.tray.attempts_per_instrument=0.1"
    )
    _sigma(cfg, write_depth_model)
    grasp_tray.run(cfg)
    attempts = pd.read_csv(cfg.paths.grasp_tray_attempts, keep_default_na=False)
    assert set(attempts["protocol"]) == {"olg", "rg"}
    # Paired: every tray under both protocols, each within the budget of round(0.1 x 31).
    assert (attempts.groupby("tray")["protocol"].nunique() == 2).all()
    assert attempts.groupby(["tray", "protocol"]).size().max() <= 3
    assert set(attempts.loc[attempts["picked"] == 0, "failure"]) <= set(CAUSES)
    assert (attempts.loc[attempts["picked"] > 0, "failure"] == "").all()
    report = json.loads(Path(cfg.paths.grasp_tray).read_text())
    assert report["not_run"] == [] and report["instruments_per_tray"] == 31
    for protocol in ("olg", "rg"):
        metrics = report[protocol]
        assert metrics["trays"] == 2
        interval = metrics["cleared_fraction_ci"]
        assert interval["low"] <= metrics["cleared_fraction"] <= interval["high"]
    folder = Path(cfg.paths.grasp_tray_figures)
    assert (folder / SNAPSHOTS).stat().st_size > 5_000 and (folder / REMAINING).is_file()


def test_tray_stage_needs_a_protocol(stage_config, write_depth_model):
    cfg = stage_config("grasp_tray", "grasp.tray.protocols=[]")
    _sigma(cfg, write_depth_model)
    with pytest.raises(ValueError, match="grasp.tray.protocols is empty"):
        grasp_tray.run(cfg)


def test_tray_stage_runs_the_known_protocols_and_names_the_others():
    # arg runs once the adaptive protocol is in rsn.grasp.analysis.traces.PROTOCOLS.
    known = [p for p in ("olg", "rg", "arg") if p in PROTOCOLS]
    assert grasp_tray._protocols({"protocols": ["olg", "rg", "arg", "xyz"]}) == (
        known,
        [p for p in ("olg", "rg", "arg", "xyz") if p not in known],
    )
