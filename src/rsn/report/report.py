"""DVC stage ``report``: the paper's claims judged, and its numbers beside ours, with the figures,
in Markdown and HTML.

Every number in the report is read from the metrics files that ``dvc metrics show`` reads (the
paths are in the report's tables, ``conf/report/experiments.yaml`` and ``figures.yaml``, deps of
the stage read by :mod:`rsn.report.tables`) and the verdicts from ``paths.claims`` (stage
``claims``), so the report, DVC and MLflow cannot disagree. The claims figure
(``paths.claims_figure``, also stage ``claims``) comes first, under the title. The run's
provenance comes from git (the commit of the code: the pipeline's own outputs do not make it
dirty), ``dvc.lock`` (stage hashes) and the MLflow store (run ids and the wall time of each
stage).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf

from rsn.io import write_text
from rsn.report import tables as report_tables
from rsn.report.metrics import lookup, number, read_metrics
from rsn.report.provenance import pipeline_outputs, source_commit, stage_table
from rsn.report.render import (
    DIAGNOSES_INTRO,
    claims_diagnoses,
    claims_table,
    format_number,
    to_html,
    to_markdown,
)
from rsn.report.verdicts import VERDICTS


@dataclass(frozen=True)
class Row:
    """One compared number: the paper's value (or None), ours, and our spread (or None)."""

    label: str
    paper: float | None
    ours: float | None
    spread: float | None

    @property
    def difference(self) -> float | None:
        if self.paper is None or self.ours is None:
            return None
        return self.ours - self.paper


def compare(experiment: DictConfig | dict[str, Any]) -> list[Row]:
    """Rows of one experiment, reading its metrics file (an error names a missing one)."""
    metrics = read_metrics(experiment["metrics"])
    return [
        Row(
            row["label"],
            row.get("paper"),
            number(lookup(metrics, row["key"])),
            number(lookup(metrics, row["spread"])) if row.get("spread") else None,
        )
        for row in experiment["rows"]
    ]


def _ours(row: Row) -> str:
    text = format_number(row.ours)
    return f"{text} ± {format_number(row.spread)}" if row.spread is not None else text


def _document(
    cfg: DictConfig, rule: str, claims, tables, figures, stages, claims_figure
) -> list[tuple]:
    """The report as renderer-neutral blocks (:mod:`rsn.report.render`): the claims figure
    first, under the title."""
    commit = source_commit(pipeline_outputs("dvc.yaml", cfg.paths))
    counts = ", ".join(f"{sum(c['verdict'] == v for c in claims)} {v}" for v in VERDICTS)
    blocks: list[tuple] = [
        ("h1", cfg.report.title),
        ("figure", claims_figure),
        (
            "p",
            f"Profile {cfg.profile.name}, code at git commit {commit}. Ours is the mean ± its "
            "spread (standard deviation over folds) where the experiment has folds; "
            "difference = ours − paper.",
        ),
        ("h2", "The paper's claims"),
        ("p", f"{len(claims)} claims: {counts}. {rule}"),
        ("table", *claims_table(claims)),
    ]
    diagnoses = claims_diagnoses(claims)
    if diagnoses:
        blocks += [("p", DIAGNOSES_INTRO), ("list", diagnoses)]
    for experiment, rows in tables:
        blocks.append(("h2", experiment["name"]))
        blocks.append(
            (
                "table",
                ["metric", "paper", "ours", "difference"],
                [
                    [
                        row.label,
                        format_number(row.paper),
                        _ours(row),
                        format_number(row.difference, signed=True),
                    ]
                    for row in rows
                ],
            )
        )
        blocks.append(("code", f"config: {experiment['config']}", _config_yaml(cfg, experiment)))
    blocks.append(("h2", "Figures"))
    for figure in figures:
        blocks.append(("figure", figure))
    blocks.append(("h2", "Provenance"))
    blocks.append(
        (
            "table",
            ["stage", "DVC out md5", "MLflow run", "wall time (s)"],
            [
                [stage["stage"], stage["dvc_out_md5"], stage["mlflow_run"], stage["wall_time_s"]]
                for stage in stages
            ],
        )
    )
    return blocks


def _config_yaml(cfg: DictConfig, experiment) -> str:
    section = experiment["config"]
    return OmegaConf.to_yaml(OmegaConf.create({section: OmegaConf.select(cfg, section)}))


def run(cfg: DictConfig) -> dict[str, Any]:
    """Write ``paths.report_md`` and ``paths.report_html`` from the metrics files and figures."""
    claims = read_metrics(cfg.paths.claims)["claims"]
    table = report_tables.load(cfg, "report_claims", "report_experiments", "report_figures")
    tables = [(experiment, compare(experiment)) for experiment in table["experiments"]]
    figures = [dict(figure) for figure in table["figures"]]
    claims_figure = dict(table["claims_figure"])
    missing = [
        figure["path"] for figure in [claims_figure, *figures] if not Path(figure["path"]).is_file()
    ]
    if missing:
        raise ValueError(f"figures missing (run their stages first): {', '.join(missing)}")
    stages = stage_table("dvc.yaml", cfg.tracking)
    blocks = _document(cfg, table["claims_rule"], claims, tables, figures, stages, claims_figure)
    write_text(cfg.paths.report_md, to_markdown(blocks, base=Path(cfg.paths.report_md).parent))
    write_text(cfg.paths.report_html, to_html(blocks))
    compared = {row.label: row.ours for _, rows in tables for row in rows if row.ours is not None}
    return {
        "metrics": {"compared_values": len(compared)},
        "artifacts": [Path(cfg.paths.report_md), Path(cfg.paths.report_html)],
    }
