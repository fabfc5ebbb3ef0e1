"""Where the reported numbers come from: the code's commit, the DVC hashes, the MLflow runs."""

from __future__ import annotations

import logging
import os
import re
import subprocess
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

from rsn.report.render import format_number

log = logging.getLogger(__name__)


def pipeline_outputs(dvc_yaml: str | Path, paths: Mapping[str, str]) -> list[str]:
    """Every out of every stage in `dvc_yaml`, its ``${paths.x}`` templates filled from `paths`.

    Raises
    ------
    ValueError
        An out templated from a key that `paths` lacks.
    """
    stages = yaml.safe_load(Path(dvc_yaml).read_text(encoding="utf-8"))["stages"]

    def fill(match: re.Match) -> str:
        key = match.group(1)
        if key not in paths:
            raise ValueError(f"{dvc_yaml}: out template ${{paths.{key}}} names no paths key")
        return str(paths[key])

    outs = []
    for stage in stages.values():
        for out in stage.get("outs", []):
            template = next(iter(out)) if isinstance(out, dict) else out
            outs.append(re.sub(r"\$\{paths\.([A-Za-z0-9_]+)\}", fill, template))
    return outs


def source_commit(outputs: list[str]) -> str:
    """The checked-out commit, with ``-dirty`` when a tracked file that is not a pipeline output
    (nor ``dvc.lock``) has changes; ``unknown`` outside a git checkout.

    The pipeline's own outputs change while it runs, so they do not make the code dirty: a
    report written by a ``dvc repro`` from a clean checkout names that checkout's commit.
    """
    try:
        commit = _git("rev-parse", "HEAD").strip()
        changed = _git("status", "--porcelain", "--untracked-files=no").splitlines()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    ignored = [Path(path) for path in [*outputs, "dvc.lock"]]
    for line in changed:
        path = Path(line[3:].split(" -> ")[-1])
        if not any(path == out or out in path.parents for out in ignored):
            return f"{commit}-dirty"
    return commit


def _git(*args: str) -> str:
    return subprocess.run(["git", *args], capture_output=True, text=True, check=True).stdout


def stage_table(dvc_yaml: str | Path, tracking: Mapping[str, Any]) -> list[dict[str, str]]:
    """Per stage of `dvc_yaml` before the report: its DVC lock hash, its latest finished MLflow
    run id that wrote the workspace (not a Hydra run's job folder) and its wall time."""
    stages = [
        stage
        for stage in yaml.safe_load(Path(dvc_yaml).read_text(encoding="utf-8"))["stages"]
        if stage != "report"
    ]
    lock = {}
    if Path("dvc.lock").is_file():
        lock = yaml.safe_load(Path("dvc.lock").read_text(encoding="utf-8")).get("stages", {})
    runs = _latest_runs(tracking) if tracking.get("enabled", True) else {}
    table = []
    for stage in stages:
        outs = lock.get(stage, {}).get("outs", [])
        run = runs.get(stage, {})
        table.append(
            {
                "stage": stage,
                "dvc_out_md5": outs[0].get("md5", "—") if outs else "—",
                "mlflow_run": run.get("run_id", "—"),
                "wall_time_s": format_number(run.get("wall_time_s")),
            }
        )
    return table


def _latest_runs(tracking: Mapping[str, Any]) -> dict[str, dict[str, Any]]:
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
        # A Hydra run wrote its job folder (rsn.output_dir), not the outputs reported here.
        if stage and stage not in latest and "rsn.output_dir" not in run.data.tags:
            latest[stage] = {"run_id": run.info.run_id, **run.data.metrics}
    return latest
