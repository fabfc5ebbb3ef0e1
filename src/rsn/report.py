"""Stage ``report``: the paper's numbers beside ours, with the figures, in Markdown and HTML.

Every number in the report is read from the metrics files that ``dvc metrics show`` reads (the
paths are in ``conf/report/``), so the report, DVC and MLflow cannot disagree. The run's
provenance comes from git (commit), ``dvc.lock`` (stage hashes) and the MLflow store (run ids
and the wall time of each stage).
"""

from __future__ import annotations

import base64
import html
import json
import logging
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml
from omegaconf import DictConfig, OmegaConf

from rsn.io import write_text
from rsn.tracking import git_commit

log = logging.getLogger(__name__)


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


def lookup(metrics: dict[str, Any], key: str) -> float | None:
    """The number at dotted `key` in `metrics`, or None where the path is absent."""
    node: Any = metrics
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            return None
        node = node[part]
    return float(node) if isinstance(node, int | float) and not isinstance(node, bool) else None


def compare(experiment: DictConfig | dict[str, Any]) -> list[Row]:
    """Rows of one experiment, reading its metrics file.

    Raises
    ------
    ValueError
        Naming the file, when the metrics file is missing or not JSON.
    """
    path = Path(experiment["metrics"])
    try:
        metrics = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ValueError(f"{path}: metrics file missing (run its stage first)") from None
    except json.JSONDecodeError as error:
        raise ValueError(f"{path}: not valid JSON ({error})") from None
    return [
        Row(
            row["label"],
            row.get("paper"),
            lookup(metrics, row["key"]),
            lookup(metrics, row["spread"]) if row.get("spread") else None,
        )
        for row in experiment["rows"]
    ]


def format_number(value: float | None, *, signed: bool = False) -> str:
    """Three significant decimals (integers as such); ``—`` for a missing value."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "—"
    if float(value).is_integer() and abs(value) >= 10:
        return f"{value:+.0f}" if signed else f"{value:.0f}"
    return f"{value:+.3f}" if signed else f"{value:.3f}"


def _ours(row: Row) -> str:
    text = format_number(row.ours)
    return f"{text} ± {format_number(row.spread)}" if row.spread is not None else text


def provenance(stages: list[str], tracking: DictConfig | dict[str, Any]) -> list[dict[str, str]]:
    """Per stage: its DVC lock hash, its latest MLflow run id and its wall time."""
    lock = {}
    if Path("dvc.lock").is_file():
        lock = yaml.safe_load(Path("dvc.lock").read_text(encoding="utf-8")).get("stages", {})
    runs = _latest_runs(tracking) if tracking.get("enabled", True) else {}
    table = []
    for stage in stages:
        outs = lock.get(stage, {}).get("outs", [])
        digest = outs[0].get("md5", "—") if outs else "—"
        run = runs.get(stage, {})
        table.append(
            {
                "stage": stage,
                "dvc_out_md5": digest,
                "mlflow_run": run.get("run_id", "—"),
                "wall_time_s": format_number(run.get("wall_time_s")),
            }
        )
    return table


def _latest_runs(tracking: DictConfig | dict[str, Any]) -> dict[str, dict[str, Any]]:
    try:
        import mlflow

        client = mlflow.MlflowClient(os.environ.get("MLFLOW_TRACKING_URI") or tracking["uri"])
        experiment = client.get_experiment_by_name(tracking["experiment"])
        if experiment is None:
            return {}
        runs = client.search_runs(
            [experiment.experiment_id],
            filter_string="attributes.status = 'FINISHED'",
            order_by=["attributes.start_time DESC"],
            max_results=500,
        )
    except Exception as error:  # noqa: BLE001 - provenance is best effort
        log.warning("MLflow store unreadable (%s): no run ids in the report", error)
        return {}
    latest: dict[str, dict[str, Any]] = {}
    for run in runs:
        stage = run.data.tags.get("dvc.stage")
        if stage and stage not in latest:
            latest[stage] = {"run_id": run.info.run_id, **run.data.metrics}
    return latest


def _document(cfg: DictConfig, tables, figures, stages) -> list[tuple]:
    """The report as renderer-neutral blocks: ``(kind, *content)``."""
    blocks: list[tuple] = [
        ("h1", cfg.report.title),
        (
            "p",
            f"Profile {cfg.profile.name}, git commit {git_commit()}. Ours is the mean ± its "
            "spread (standard deviation over folds) where the experiment has folds; "
            "difference = ours − paper.",
        ),
    ]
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


def _figure_title(figure: dict[str, Any]) -> str:
    return f"Figure {figure['number']}: {figure['title']}"


def to_markdown(blocks: list[tuple], *, base: Path) -> str:
    """Render `blocks` as Markdown; figure paths relative to the folder `base`."""
    lines: list[str] = []
    for kind, *content in blocks:
        if kind in ("h1", "h2"):
            lines += ["#" * int(kind[1]) + " " + content[0], ""]
        elif kind == "p":
            lines += [content[0], ""]
        elif kind == "table":
            header, rows = content
            lines.append("| " + " | ".join(header) + " |")
            lines.append("|" + "---|" * len(header))
            lines += ["| " + " | ".join(str(cell) for cell in row) + " |" for row in rows]
            lines.append("")
        elif kind == "code":
            summary, text = content
            lines += [f"{summary}:", "", "```yaml", text.rstrip(), "```", ""]
        elif kind == "figure":
            (figure,) = content
            relative = os.path.relpath(figure["path"], base)
            lines += [
                f"### {_figure_title(figure)}",
                "",
                f"![Figure {figure['number']}]({relative})",
                "",
                f"{figure['caption']} (config: `{figure['config']}`)",
                "",
            ]
    return "\n".join(lines)


def to_html(blocks: list[tuple]) -> str:
    """Render `blocks` as one self-contained HTML page (figures embedded as data URIs)."""
    escape = html.escape
    parts = ["<!doctype html><html lang='en'><head><meta charset='utf-8'>"]
    for kind, *content in blocks:
        if kind == "h1":
            parts.append(f"<title>{escape(content[0])}</title><style>{_CSS}</style></head><body>")
            parts.append(f"<h1>{escape(content[0])}</h1>")
        elif kind in ("h2", "p"):
            parts.append(f"<{kind}>{escape(content[0])}</{kind}>")
        elif kind == "table":
            header, rows = content
            cells = "".join(f"<th>{escape(cell)}</th>" for cell in header)
            body = "".join(
                "<tr>" + "".join(f"<td>{escape(str(cell))}</td>" for cell in row) + "</tr>"
                for row in rows
            )
            parts.append(f"<table><tr>{cells}</tr>{body}</table>")
        elif kind == "code":
            summary, text = content
            parts.append(
                f"<details><summary>{escape(summary)}</summary><pre>{escape(text)}</pre></details>"
            )
        elif kind == "figure":
            (figure,) = content
            data = base64.b64encode(Path(figure["path"]).read_bytes()).decode("ascii")
            parts.append(
                f"<figure><img alt='Figure {figure['number']}' "
                f"src='data:image/png;base64,{data}'><figcaption><b>"
                f"{escape(_figure_title(figure))}.</b> {escape(figure['caption'])} "
                f"<i>(config: {escape(figure['config'])})</i></figcaption></figure>"
            )
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"


_CSS = """
body { font: 15px/1.45 system-ui, sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em;
       color: #222; }
table { border-collapse: collapse; margin: .5em 0 1em; }
th, td { border: 1px solid #ccc; padding: .3em .7em; text-align: right; }
th:first-child, td:first-child { text-align: left; }
th { background: #f2f2f2; }
figure { margin: 1.5em 0; }
figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 14px; color: #444; margin-top: .4em; }
pre { background: #f7f7f7; padding: .6em; overflow-x: auto; font-size: 13px; }
"""


def run(cfg: DictConfig) -> dict[str, Any]:
    """Write ``paths.report_md`` and ``paths.report_html`` from the metrics files and figures."""
    tables = [(experiment, compare(experiment)) for experiment in cfg.report.experiments]
    figures = [dict(figure) for figure in cfg.report.figures]
    missing = [figure["path"] for figure in figures if not Path(figure["path"]).is_file()]
    if missing:
        raise ValueError(f"figures missing (run their stages first): {', '.join(missing)}")
    stages = provenance(list(cfg.report.stages), cfg.tracking)
    blocks = _document(cfg, tables, figures, stages)
    write_text(cfg.paths.report_md, to_markdown(blocks, base=Path(cfg.paths.report_md).parent))
    write_text(cfg.paths.report_html, to_html(blocks))
    compared = {row.label: row.ours for _, rows in tables for row in rows if row.ours is not None}
    return {
        "metrics": {"compared_values": len(compared)},
        "artifacts": [Path(cfg.paths.report_md), Path(cfg.paths.report_html)],
    }
