"""DVC stage ``grasp_analyse``: success, false alarms, the t-test and Figures 8 and 13, from traces.

The stage reads force traces only (:mod:`rsn.grasp.traces`): ``grasp.source = sim`` reads the
rig's (``paths.grasp_traces``); ``grasp.source = logs`` reads a real robot's logs in the same
format from the folder ``grasp.logs``. sigma_ref and its validation accuracy are copied from
``paths.grasp_sigma`` when that file exists (the rig's pose calibration).

Outputs: ``paths.grasp_metrics`` (``{"rg"|"olg": {"success_rate", "false_alarm_rate",
"per_instrument": {...}}, "p_value", ...}``), ``paths.grasp_reports/per_instrument.csv`` (Figure
13's data), ``paths.grasp_figures/fig8_trace.png`` and ``fig13_success.png``.
"""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
from omegaconf import DictConfig

from rsn.grasp.analysis import contact_peaks, paired_t_test, protocol_rates, summarise
from rsn.grasp.figures import success_figure, trace_figure
from rsn.grasp.traces import read_traces
from rsn.io import atomic_path, write_json

PAPER = {
    "rg": {"success_rate": 0.92, "false_alarm_rate": 0.13},
    "olg": {"success_rate": 0.64, "false_alarm_rate": 0.063},
    "p_value": 0.029,
}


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


def _figure8_trace(traces: list[pd.DataFrame]) -> pd.DataFrame:
    # A successful single-pick RG trial with as close to three contact peaks as there is (the
    # paper's Figure 8: first contact, a contact after correcting, the final stable one).
    candidates = [t for t in traces if t["protocol"].iloc[0] == "rg"] or traces
    return max(
        candidates,
        key=lambda t: (
            int(t["n_picked"].iloc[0]) == 1,
            -abs(len(contact_peaks(t)) - 3),
            str(t["trial"].iloc[0]),
        ),
    )


def run(cfg: DictConfig) -> dict:
    """Stage entry: read and validate the traces, compute the rates and the test, draw."""
    folder = trace_folder(cfg)
    traces = read_traces(folder)
    summary = summarise(traces)
    rates = protocol_rates(summary)
    metrics = {
        **rates,
        "p_value": paired_t_test(rates),
        "source": str(cfg.grasp.source),
        "paper": PAPER,
    }
    sigma_path = Path(cfg.paths.grasp_sigma)
    if sigma_path.is_file():
        sigma = json.loads(sigma_path.read_text(encoding="utf-8"))
        metrics["sigma_ref"] = sigma["sigma_ref"]
        metrics["sigma_ref_validation_accuracy"] = sigma["validation_accuracy"]
    figures = Path(cfg.paths.grasp_figures)
    per_instrument = pd.DataFrame(
        [
            {"instrument": instrument, "protocol": protocol, **values}
            for protocol, block in rates.items()
            for instrument, values in block["per_instrument"].items()
        ]
    )
    table_path = Path(cfg.paths.grasp_reports) / "per_instrument.csv"
    with atomic_path(table_path) as tmp:
        per_instrument.to_csv(tmp, index=False)
    sample = _figure8_trace(traces)
    metrics["figure8_trial"] = str(sample["trial"].iloc[0])
    trace_figure(figures / "fig8_trace.png", sample, contact_peaks(sample))
    success_figure(figures / "fig13_success.png", per_instrument)
    write_json(cfg.paths.grasp_metrics, metrics)
    return {
        "metrics": {k: v for k, v in metrics.items() if k != "paper"},
        "artifacts": [cfg.paths.grasp_metrics, str(table_path), str(figures)],
    }
