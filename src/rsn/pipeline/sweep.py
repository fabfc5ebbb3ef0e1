"""Summary of a sweep: one metric against the swept values, the best trial marked.

``python -m rsn.pipeline.sweep MULTIRUN_FOLDER --metric KEY``
    Reads a Hydra multirun folder (``multirun/DATE/TIME`` or any ``hydra.sweep.dir``): each job
    folder's ``.hydra/overrides.yaml`` gives the trial, its JSON outputs (rebased under the job
    folder by :mod:`rsn.pipeline.cli`) give the metrics, keyed ``FILE_STEM.dotted.key``
    (``search.validation_accuracy.roi_hog``).
``python -m rsn.pipeline.sweep --mlflow STAGE --metric KEY [--sweep-dir FOLDER]``
    Reads the MLflow runs of stage ``STAGE`` that belong to one multirun (tag ``rsn.sweep_dir``;
    the latest by default): the same sweep, from the store, with the metrics the stage logged.
``python -m rsn.pipeline.sweep --dvc-exps --metric KEY``
    Reads the DVC experiments of the workspace (``dvc exp show --json``): each experiment is a
    trial, the params that differ between them are the swept values, the metrics are the
    top-level ``metrics:`` file (``reports/headline.json:rec_accuracy``) and any other JSON
    output git carries, read from the experiment's commit when ``--metric`` names it, keyed
    ``PATH:dotted.key`` (``reports/recognition/search.json:validation_accuracy.roi_hog``).

It writes ``sweep.csv``, ``sweep.md`` (a table, best row marked) and ``sweep.png`` (the metric
against each swept key) into ``--out`` (default: the multirun folder, or ``sweeps/`` for the
other sources), prints the table, and warns when the best value of a swept key sits on the edge
of its grid (the optimum may lie beyond it).
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd
import yaml

from rsn.figures import new_figure, save_figure
from rsn.io import write_text
from rsn.pipeline.sweep_trials import Trial, read_dvc_exps, read_mlflow, read_multirun

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Summary:
    """A sweep reduced to its table: one row per trial, the swept keys and the metric."""

    table: pd.DataFrame
    swept: list[str]
    metric: str
    best: list[int]
    warnings: list[str]


def summarise(trials: list[Trial], metric: str, *, maximise: bool = True) -> Summary:
    """The table of `metric` against the swept keys, the best row(s) and the grid-edge warnings.

    Parameters
    ----------
    trials : list of Trial
    metric : str
        A metric key every trial has (see :func:`candidate_metrics`).
    maximise : bool, keyword-only
        Whether larger is better.

    Raises
    ------
    ValueError
        When no trial has `metric` or no override varies between the trials.
    """
    keys = sorted({key for trial in trials for key in trial.overrides})
    swept = [key for key in keys if len({_hashable(t.overrides.get(key)) for t in trials}) > 1]
    if not swept:
        raise ValueError("no override varies between the trials: nothing was swept")
    missing = [trial.name for trial in trials if metric not in trial.metrics]
    if len(missing) == len(trials):
        raise ValueError(
            f"no trial has metric {metric!r}; candidates: {candidate_metrics(trials, swept)}"
        )
    table = pd.DataFrame(
        {
            "trial": [trial.name for trial in trials],
            **{key: [trial.overrides.get(key) for trial in trials] for key in swept},
            metric: [trial.metrics.get(metric, float("nan")) for trial in trials],
        }
    )
    values = table[metric]
    target = values.max() if maximise else values.min()
    best = [int(i) for i in table.index[values == target]]
    warnings = []
    if missing:
        warnings.append(f"trials without {metric}: {', '.join(missing)} (failed jobs?)")
    if len(best) > 1:
        names = ", ".join(str(table.loc[i, "trial"]) for i in best)
        warnings.append(f"{len(best)} trials tie for best ({names})")
    for key in swept:
        grid = [_hashable(g) for g in _grid(table[key].tolist())]
        at_best = {_hashable(table.loc[i, key]) for i in best}
        # A key the best trials span end to end is flat there: no edge to look beyond.
        if len(grid) < 2 or at_best >= set(grid):
            continue
        for edge in dict.fromkeys(g for g in (grid[0], grid[-1]) if g in at_best):
            value = next(table.loc[i, key] for i in best if _hashable(table.loc[i, key]) == edge)
            warnings.append(
                f"best {key}={_show(value)} sits on the edge of its grid "
                f"[{', '.join(_show(g) for g in _grid(table[key].tolist()))}]: "
                "the optimum may lie beyond it"
            )
    return Summary(table, swept, metric, best, warnings)


def candidate_metrics(trials: list[Trial], swept: list[str]) -> list[str]:
    """Metrics that vary between the trials, other than copies of the swept values."""
    names = sorted({key for trial in trials for key in trial.metrics})
    swept_values = [[_hashable(t.overrides.get(key)) for t in trials] for key in swept]
    out = []
    for name in names:
        column = [t.metrics.get(name) for t in trials]
        if len(set(column)) > 1 and [_hashable(v) for v in column] not in swept_values:
            out.append(name)
    return out


def _hashable(value: Any) -> Any:
    if isinstance(value, list):
        return tuple(_hashable(v) for v in value)
    if isinstance(value, dict):
        return tuple(sorted((k, _hashable(v)) for k, v in value.items()))
    return value


def _grid(values: list[Any]) -> list[Any]:
    """The distinct values of a swept key in grid order: sorted when comparable, else as given."""
    distinct: list[Any] = []
    for value in values:
        if _hashable(value) not in [_hashable(d) for d in distinct]:
            distinct.append(value)
    try:
        return sorted(distinct, key=_hashable)
    except TypeError:
        return distinct


def _show(value: Any) -> str:
    return json.dumps(value) if isinstance(value, list | dict) else str(value)


def to_markdown(summary: Summary) -> str:
    """The table as Markdown, the best row(s) in bold and marked, warnings below."""
    header = ["trial", *summary.swept, summary.metric, ""]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for i, row in summary.table.iterrows():
        cells = [str(row["trial"]), *(_show(row[k]) for k in summary.swept)]
        cells.append(f"{row[summary.metric]:.4f}")
        mark = "best" if i in summary.best else ""
        if mark:
            cells = [f"**{cell}**" for cell in cells]
        lines.append("| " + " | ".join([*cells, mark]) + " |")
    lines += [f"\nWarning: {warning}" for warning in summary.warnings]
    return "\n".join(lines) + "\n"


def plot(summary: Summary, path: Path) -> Path:
    """One panel per swept key: the metric against its grid, the best trial starred."""
    figure, axes = new_figure(
        1, len(summary.swept), figsize=(4.2 * len(summary.swept), 3.4), squeeze=False
    )
    table = summary.table
    for axis, key in zip(axes[0], summary.swept, strict=True):
        grid = _grid(table[key].tolist())
        position = {_hashable(value): k for k, value in enumerate(grid)}
        others = [other for other in summary.swept if other != key]
        # Grouped by the other keys' hashable form: a list value (a HOG size) is not a key.
        groups = (
            table.groupby([table[o].map(_hashable) for o in others], sort=False, dropna=False)
            if others
            else [((), table)]
        )
        for _, group in groups:
            order = sorted(group.index, key=lambda i: position[_hashable(table.loc[i, key])])
            x = [position[_hashable(table.loc[i, key])] for i in order]
            name = ", ".join(f"{o}={_show(group[o].iloc[0])}" for o in others)
            axis.plot(x, table.loc[order, summary.metric], "o-", label=name or None)
        for i in summary.best:
            axis.plot(
                position[_hashable(table.loc[i, key])],
                table.loc[i, summary.metric],
                marker="*",
                markersize=16,
                color="crimson",
                linestyle="none",
                label="best",
            )
        axis.set_xticks(range(len(grid)), [_show(value) for value in grid], rotation=20)
        axis.set_xlabel(key)
        axis.set_ylabel(summary.metric)
        axis.grid(alpha=0.3)
        axis.legend(fontsize=7)
    return save_figure(figure, path)


def write_summary(summary: Summary, out: Path) -> list[Path]:
    """Write ``sweep.csv``, ``sweep.md`` and ``sweep.png`` into `out`; return their paths."""
    csv = out / "sweep.csv"
    frame = summary.table.assign(best=[i in summary.best for i in summary.table.index])
    frame = frame.map(lambda v: _show(v) if isinstance(v, list | dict) else v)
    write_text(csv, frame.to_csv(index=False))
    markdown = out / "sweep.md"
    write_text(markdown, to_markdown(summary))
    return [csv, markdown, plot(summary, out / "sweep.png")]


def main(argv: list[str] | None = None) -> int:
    """Command line (see the module docstring)."""
    parser = argparse.ArgumentParser(
        prog="python -m rsn.pipeline.sweep", description=__doc__.split("\n")[0]
    )
    parser.add_argument("folder", nargs="?", type=Path, help="a Hydra multirun folder")
    parser.add_argument("--mlflow", metavar="STAGE", help="read the runs of STAGE from MLflow")
    parser.add_argument("--sweep-dir", help="with --mlflow: the multirun (default: the latest)")
    parser.add_argument("--dvc-exps", action="store_true", help="read the DVC experiments")
    parser.add_argument("--metric", help="the metric key (listed when omitted or ambiguous)")
    parser.add_argument("--minimise", action="store_true", help="smaller is better")
    parser.add_argument("--out", type=Path, help="output folder")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    try:
        trials, out = _read(args)
        if args.metric is None:
            keys = sorted({key for trial in trials for key in trial.overrides})
            swept = [k for k in keys if len({_hashable(t.overrides.get(k)) for t in trials}) > 1]
            candidates = candidate_metrics(trials, swept)
            if len(candidates) != 1:
                raise ValueError(f"name the metric with --metric; candidates: {candidates}")
            args.metric = candidates[0]
        summary = summarise(trials, args.metric, maximise=not args.minimise)
        written = write_summary(summary, out)
    except ValueError as error:
        print(f"rsn.pipeline.sweep: error: {error}", file=sys.stderr)
        return 1
    print(to_markdown(summary), end="")
    for warning in summary.warnings:
        log.warning("warning: %s", warning)
    print("written: " + ", ".join(str(path) for path in written))
    return 0


def _read(args: argparse.Namespace) -> tuple[list[Trial], Path]:
    from rsn.pipeline.config import CONF_DIR, PARAMS
    from rsn.pipeline.tracking import store_root, store_uri

    sources = [args.folder is not None, args.mlflow is not None, args.dvc_exps]
    if sum(sources) != 1:
        raise ValueError("give exactly one of: a multirun folder, --mlflow STAGE, --dvc-exps")
    if args.folder is not None:
        return read_multirun(args.folder), args.out or args.folder
    if args.dvc_exps:
        files = [args.metric.partition(":")[0]] if args.metric and ":" in args.metric else []
        return read_dvc_exps(CONF_DIR.parent, files=files), args.out or Path("sweeps/dvc-exps")
    tracking = yaml.safe_load(PARAMS.read_text(encoding="utf-8"))["tracking"]
    uri = store_uri(tracking, store_root(CONF_DIR.parent))
    trials = read_mlflow(uri, tracking["experiment"], args.mlflow, args.sweep_dir)
    return trials, args.out or Path("sweeps") / args.mlflow


if __name__ == "__main__":
    sys.exit(main())
