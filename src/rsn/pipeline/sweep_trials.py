"""The trials of a sweep, from the three places a sweep leaves them (see :mod:`rsn.pipeline.sweep`).

A Hydra multirun folder (:func:`read_multirun`), the MLflow runs of one multirun
(:func:`read_mlflow`) and the DVC experiments of the workspace (:func:`read_dvc_exps`).
"""

from __future__ import annotations

import json
import subprocess
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from rsn.pipeline.tracking import numeric_leaves


@dataclass(frozen=True)
class Trial:
    """One job of a sweep: its name, its overrides (parsed values) and its numeric metrics."""

    name: str
    overrides: dict[str, Any]
    metrics: dict[str, float]


def read_multirun(folder: Path) -> list[Trial]:
    """The trials of the Hydra multirun `folder` (one job folder each, numbered).

    Raises
    ------
    ValueError
        When `folder` holds no job folder (no ``*/.hydra/overrides.yaml``).
    """
    jobs = sorted(
        (path.parent.parent for path in folder.glob("*/.hydra/overrides.yaml")),
        key=lambda job: (
            not job.name.isdigit(),
            int(job.name) if job.name.isdigit() else 0,
            job.name,
        ),
    )
    if not jobs:
        raise ValueError(f"{folder}: not a Hydra multirun folder (no */.hydra/overrides.yaml)")
    trials = []
    for job in jobs:
        overrides = yaml.safe_load((job / ".hydra/overrides.yaml").read_text(encoding="utf-8"))
        metrics: dict[str, float] = {}
        for path in sorted(job.rglob("*.json")):
            if ".hydra" in path.relative_to(job).parts:
                continue
            try:
                data = json.loads(path.read_text(encoding="utf-8"))
            except json.JSONDecodeError as error:
                raise ValueError(f"{path}: not JSON ({error})") from None
            if isinstance(data, Mapping):
                metrics |= {f"{path.stem}.{k}": v for k, v in numeric_leaves(data).items()}
        trials.append(Trial(job.name, _parse_overrides(overrides or []), metrics))
    return trials


def read_mlflow(uri: str, experiment: str, stage: str, sweep_dir: str | None) -> list[Trial]:
    """The runs of `stage` in one multirun (`sweep_dir`, default: the latest) as trials."""
    import mlflow

    client = mlflow.MlflowClient(uri)
    found = client.get_experiment_by_name(experiment)
    if found is None:
        raise ValueError(f"{uri}: no MLflow experiment {experiment!r}")
    runs = [
        run
        for run in client.search_runs(
            [found.experiment_id],
            filter_string=f"attributes.run_name = '{stage}'",
            order_by=["attributes.start_time DESC"],
            max_results=5000,
        )
        if "rsn.sweep_dir" in run.data.tags
    ]
    if not runs:
        raise ValueError(f"{uri}: no multirun runs of stage {stage!r} in {experiment!r}")
    chosen = sweep_dir or runs[0].data.tags["rsn.sweep_dir"]
    runs = [run for run in runs if run.data.tags["rsn.sweep_dir"] == str(chosen)]
    if not runs:
        raise ValueError(f"{uri}: no runs of stage {stage!r} in sweep {chosen}")
    runs.sort(key=lambda run: int(run.data.tags.get("hydra.job.num", 0)))
    return [
        Trial(
            run.data.tags.get("hydra.job.num", run.info.run_id),
            _parse_overrides(run.data.tags.get("rsn.overrides", "").split()),
            dict(run.data.metrics),
        )
        for run in runs
    ]


def read_dvc_exps(repo: Path, *, files: Iterable[str] = ()) -> list[Trial]:
    """The DVC experiments of `repo` (``dvc exp show --json``) as trials.

    `files` are JSON files (paths relative to `repo`) read from each experiment's commit
    besides its declared metrics: the reports git carries that ``metrics:`` leaves out.
    """
    shown = subprocess.run(
        ["dvc", "exp", "show", "--json"], cwd=repo, capture_output=True, text=True, check=False
    )
    if shown.returncode != 0:
        raise ValueError(f"dvc exp show failed: {shown.stderr.strip()}")
    trials = []
    for commit in json.loads(shown.stdout):
        for experiment in commit.get("experiments") or []:
            for revision in experiment.get("revs", []):
                data = revision.get("data") or {}
                params = ((data.get("params") or {}).get("params.yaml") or {}).get("data") or {}
                contents = {
                    file: content.get("data") or {}
                    for file, content in (data.get("metrics") or {}).items()
                }
                for file in set(files) - set(contents):
                    contents[file] = _committed_json(repo, data.get("rev", ""), file)
                metrics: dict[str, float] = {}
                for file, content in contents.items():
                    metrics |= {f"{file}:{k}": v for k, v in numeric_leaves(content).items()}
                name = revision.get("name") or experiment.get("name") or data.get("rev", "?")
                trials.append(Trial(str(name), _flatten(params), metrics))
    if not trials:
        raise ValueError(f"{repo}: no DVC experiments (dvc exp show lists none)")
    return trials


def _committed_json(repo: Path, revision: str, file: str) -> dict[str, Any]:
    shown = subprocess.run(
        ["git", "show", f"{revision}:{file}"], cwd=repo, capture_output=True, text=True
    )
    if shown.returncode != 0:
        raise ValueError(
            f"{file}: not in experiment commit {revision[:10]} ({shown.stderr.strip()})"
        )
    try:
        return json.loads(shown.stdout)
    except json.JSONDecodeError as error:
        raise ValueError(f"{file} at {revision[:10]}: not JSON ({error})") from None


def _flatten(tree: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    flat: dict[str, Any] = {}
    for key, value in tree.items():
        if isinstance(value, Mapping):
            flat |= _flatten(value, f"{prefix}{key}.")
        else:
            flat[f"{prefix}{key}"] = value
    return flat


def _parse_overrides(overrides: Iterable[str]) -> dict[str, Any]:
    parsed = {}
    for override in overrides:
        key, _, value = override.partition("=")
        if key.startswith("hydra."):
            continue
        try:
            parsed[key.lstrip("+~")] = yaml.safe_load(value)
        except yaml.YAMLError:
            parsed[key.lstrip("+~")] = value
    return parsed
