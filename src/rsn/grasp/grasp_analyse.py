"""DVC stage ``grasp_analyse``: the grasping experiment's numbers and figures, from traces.

The stage reads force traces only (:mod:`rsn.grasp.analysis.traces`, per-trial columns in
:mod:`rsn.grasp.analysis.outcomes`): ``grasp.source = sim`` reads the rig's
(``paths.grasp_traces``); ``grasp.source = logs`` reads a real robot's logs in the same format from
the folder ``grasp.logs``. With ``sim`` it also reads, when they exist, the rig's trial table
(``paths.grasp_trials``: each trial's true pose class, for the misalignment per pose class) and its
sensing bench (``paths.grasp_sensing_bench``, :mod:`rsn.grasp.analysis.sensing_errors`); sigma_ref
and its validation accuracy are copied from ``paths.grasp_sigma`` when that exists.

Outputs, ``paths.grasp_metrics`` (headline-sized)::

    {"rg" | "olg" | "arg": protocol_summary of the paper study
    (rsn.grasp.analysis.protocol_summary),
     "p_value": the paper's per-type paired one-tailed t-test, "rg_minus_olg" (and its
     "_ci"), "mcnemar_p": the paired difference in success and the exact one-sided McNemar
     test on the paper study's paired scenes, "false_alarm_share": the light instrument's
     share of its false alarms, "powered": paired_comparison of the powered study
     (rsn.grasp.analysis.comparison) or None, "powered_protocols": {protocol: protocol_summary of
     the powered study}, "powered_arg": paired_comparison of RG against the adaptive ARG in the
     powered study (McNemar on double picks and on success) or None, "sensitivity":
     [sensitivity_curve levels], "dose_response": the logistic curves and OLG's added error at the
     paper's OLG rate (rsn.grasp.analysis.comparison.dose_response) or None, "sensing":
     sensing_errors headline or None, "normal_error_deg": {true pose: {"n", "optical", "approach":
     {"median", "p90"}}} of the powered study's approaches (sim only, from the trial table) or None,
     "press_load_n": {protocol: {"n", "median", "p90", "max", "over_limit"}} of the powered study's
     presses against the arm's force limit ``grasp.rig.wrist_max_force`` (sim only) or None,
     "source", "paper", "figure8_trial", ...}

``paths.grasp_reports/details.json`` (per batch, per type, per surface),
``paths.grasp_reports/per_instrument.csv`` (Figure 13's data) and the figures in
``paths.grasp_figures``: ``fig8_trace.png``, ``fig13_success.png``, ``sensing_bench.png`` and
``sensitivity.png`` (the last two say "not measured" when their study did not run).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
from omegaconf import DictConfig, OmegaConf

from rsn.grasp.analysis.comparison import (
    dose_response,
    paired_comparison,
    per_type_p,
    sensitivity_curve,
)
from rsn.grasp.analysis.contact_peaks import contact_peaks, figure8_trace
from rsn.grasp.analysis.outcomes import trial_outcomes, with_true_pose
from rsn.grasp.analysis.protocol_summary import per_instrument_table, protocol_summary
from rsn.grasp.analysis.sensing_errors import read_sensing_bench, sensing_errors
from rsn.grasp.analysis.traces import read_traces
from rsn.grasp.figures.grasping import (
    sensing_figure,
    sensitivity_figure,
    success_figure,
    trace_figure,
)
from rsn.io import atomic_path, write_json


def trace_folder(cfg: DictConfig) -> Path:
    """The folder the traces come from, per ``grasp.source``."""
    source = cfg.grasp.source
    if source == "sim":
        return Path(cfg.paths.grasp_traces)
    if source == "logs":
        if not cfg.grasp.logs:
            raise ValueError("grasp.source = logs needs grasp.logs = <folder of trace CSV files>")
        return Path(cfg.grasp.logs)
    raise ValueError(f"grasp.source = {source!r}: expected 'sim' or 'logs'")


def run(cfg: DictConfig) -> dict:
    """Stage entry: read and validate the traces, compute the rates and tests, draw."""
    settings = cfg.grasp.analysis
    confidence, light = float(settings.confidence), str(settings.light_instrument)
    folder = trace_folder(cfg)
    traces = read_traces(folder)
    outcomes = trial_outcomes(traces, sorted(folder.glob("*.csv")))
    trials_path = Path(cfg.paths.grasp_trials)
    if cfg.grasp.source == "sim" and trials_path.is_file():
        outcomes = with_true_pose(outcomes, trials_path)
    studies = {study: rows for study, rows in outcomes.groupby("study", sort=True)}
    if "paper" not in studies:
        raise ValueError(f"{folder}: no trace of study 'paper' (the paper-protocol row)")
    metrics, details = _paper_row(studies["paper"], confidence=confidence, light=light)
    metrics["powered"] = metrics["powered_arg"] = None
    if "powered" in studies:
        powered = studies["powered"]
        metrics["powered"], details["powered"] = paired_comparison(
            powered, confidence=confidence, light_instrument=light
        )
        metrics["powered_protocols"] = {
            protocol: protocol_summary(rows, confidence=confidence)
            for protocol, rows in powered.groupby("protocol", sort=True)
        }
        if "arg" in set(powered["protocol"]):
            metrics["powered_arg"], details["powered_arg"] = paired_comparison(
                powered, confidence=confidence, light_instrument=light, protocols=("rg", "arg")
            )
    sensitivity = studies.get("sensitivity", outcomes.iloc[:0])
    metrics["sensitivity"] = sensitivity_curve(sensitivity, confidence=confidence)
    metrics["dose_response"] = dose_response(
        sensitivity,
        target_rate=float(cfg.report.paper.grasping.success_rate.olg),
        confidence=confidence,
        resamples=int(settings.dose_resamples),
        seed=int(cfg.seed),
    )
    figures = Path(cfg.paths.grasp_figures)
    metrics["sensing"], details["sensing_per_surface"] = _sensing(
        cfg, figures / "sensing_bench.png"
    )
    sensitivity_figure(
        figures / "sensitivity.png",
        metrics["sensitivity"],
        metrics["dose_response"],
        paper=dict(cfg.report.paper.grasping.success_rate),
    )
    metrics.update(_sigma(Path(cfg.paths.grasp_sigma)))
    simulated = cfg.grasp.source == "sim" and trials_path.is_file()
    metrics["normal_error_deg"] = _normal_errors(trials_path) if simulated else None
    metrics["press_load_n"] = (
        _press_loads(trials_path, limit=float(cfg.grasp.rig.wrist_max_force)) if simulated else None
    )
    per_instrument = per_instrument_table(
        outcomes[outcomes["study"] != "sensitivity"], confidence=confidence
    )
    table_path = Path(cfg.paths.grasp_reports) / "per_instrument.csv"
    with atomic_path(table_path) as tmp:
        per_instrument.to_csv(tmp, index=False)
    sample = figure8_trace(traces)
    metrics["figure8_trial"] = str(sample["trial"].iloc[0])
    trace_figure(figures / "fig8_trace.png", sample, contact_peaks(sample))
    success_figure(figures / "fig13_success.png", per_instrument)
    metrics["source"] = str(cfg.grasp.source)
    metrics["paper"] = OmegaConf.to_container(cfg.report.paper.grasping, resolve=True)
    details_path = Path(cfg.paths.grasp_reports) / "details.json"
    write_json(details_path, details)
    write_json(cfg.paths.grasp_metrics, metrics)
    return {
        "metrics": {k: v for k, v in metrics.items() if k not in ("paper", "sensitivity")},
        "artifacts": [cfg.paths.grasp_metrics, str(details_path), str(table_path), str(figures)],
    }


def _paper_row(paper: pd.DataFrame, *, confidence: float, light: str) -> tuple[dict, dict]:
    # The paper's protocol: each protocol's summary, the paper's t-test, and the paired view.
    metrics = {
        protocol: protocol_summary(rows, confidence=confidence)
        for protocol, rows in paper.groupby("protocol", sort=True)
    }
    pairs, detail = paired_comparison(paper, confidence=confidence, light_instrument=light)
    alarms = pairs["false_alarms"]
    metrics.update(
        p_value=per_type_p(paper),
        rg_minus_olg=pairs["success"]["rg_minus_olg"],
        rg_minus_olg_ci=pairs["success"]["rg_minus_olg_ci"],
        mcnemar_p=pairs["mcnemar_p"],
        false_alarm_share={
            "instrument": light,
            "share": alarms[f"{light}_share"],
            "ci": alarms[f"{light}_share_ci"],
            "false_alarms": alarms["total"],
        },
    )
    return metrics, {"paper": detail}


def _sensing(cfg: DictConfig, figure: Path) -> tuple[dict | None, dict | None]:
    # The rig's sensing bench (sim only: a robot's logs come without one), and its figure.
    bench_path, bench = Path(cfg.paths.grasp_sensing_bench), None
    max_tilt = float(cfg.grasp.bench.goal_max_tilt_deg)
    headline = per_surface = None
    if cfg.grasp.source == "sim" and bench_path.is_file():
        bench = read_sensing_bench(bench_path)
        headline, per_surface = sensing_errors(bench, max_tilt_deg=max_tilt)
    sensing_figure(figure, bench, max_tilt_deg=max_tilt)
    return headline, per_surface


def _normal_errors(trials_path: Path) -> dict | None:
    # The optical approach's error against the target's true face normal, per true pose, on the
    # powered study's scenes (one approach per scene, shared by the protocols): the depth
    # estimate alone (optical) and with the hand-eye error on top (approach), median and p90.
    # None for a table without them (one that records only the true pose).
    trials = pd.read_csv(trials_path)
    needed = {"study", "instrument", "scene", "true_pose", "optical_error_deg", "pose_error_deg"}
    if not needed <= set(trials.columns):
        return None
    scenes = trials[trials["study"] == "powered"].drop_duplicates(["instrument", "scene"])
    out = {}
    for pose, rows in scenes.groupby("true_pose", sort=True):
        out[pose] = {"n": len(rows)}
        for name, column in (("optical", "optical_error_deg"), ("approach", "pose_error_deg")):
            values = rows[column].to_numpy(float)
            out[pose][name] = {
                "median": float(np.median(values)),
                "p90": float(np.percentile(values, 90)),
            }
    return out


def _press_loads(trials_path: Path, *, limit: float) -> dict | None:
    # Each powered trial's largest guard-read summed axial load from the approach to the end of
    # the grasp, per protocol: does the arm keep its force limit? ``over_limit``: the share
    # above it. None for a table without the column.
    trials = pd.read_csv(trials_path)
    if "press_load_n" not in trials.columns:
        return None
    out = {}
    for protocol, rows in trials[trials["study"] == "powered"].groupby("protocol", sort=True):
        loads = rows["press_load_n"].to_numpy(float)
        out[protocol] = {
            "n": len(loads),
            "median": float(np.median(loads)),
            "p90": float(np.percentile(loads, 90)),
            "max": float(loads.max()),
            "over_limit": float(np.mean(loads > limit)),
        }
    return out


def _sigma(path: Path) -> dict:
    # The rig's pose calibration, when the rig ran (a robot's logs have none).
    if not path.is_file():
        return {}
    sigma = json.loads(path.read_text(encoding="utf-8"))
    return {
        "sigma_ref": sigma["sigma_ref"],
        "sigma_ref_validation_accuracy": sigma["validation_accuracy"],
    }
