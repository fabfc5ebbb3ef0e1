"""The sweep summary on multirun folders and MLflow stores with known answers."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest
import yaml

from rsn.pipeline.sweep import main, summarise
from rsn.pipeline.sweep_trials import read_dvc_exps, read_mlflow, read_multirun
from rsn.pipeline.tracking import stage_run

PNG = b"\x89PNG\r\n\x1a\n"


def _multirun(root: Path, grid: list[tuple[list[str], dict]]) -> Path:
    for job, (overrides, result) in enumerate(grid):
        folder = root / str(job)
        (folder / ".hydra").mkdir(parents=True)
        (folder / ".hydra/overrides.yaml").write_text(yaml.safe_dump(overrides))
        (folder / "reports/recognition").mkdir(parents=True)
        (folder / "reports/recognition/search.json").write_text(json.dumps(result))
    return root


def _search(order: int, accuracy: float) -> tuple[list[str], dict]:
    return (
        ["recognition.search.features=[efd]", f"recognition.efd.order={order}"],
        {"trial": {"efd.order": order}, "validation_accuracy": {"efd": accuracy}},
    )


def test_the_best_trial_inside_the_grid_draws_no_warning(tmp_path: Path) -> None:
    folder = _multirun(
        tmp_path, [_search(order, acc) for order, acc in [(1, 0.5), (3, 0.9), (2, 0.7), (6, 0.8)]]
    )
    trials = read_multirun(folder)
    assert [t.name for t in trials] == ["0", "1", "2", "3"]
    summary = summarise(trials, "search.validation_accuracy.efd")
    assert summary.swept == ["recognition.efd.order"]
    assert summary.best == [1] and summary.warnings == []


def test_a_best_on_the_grids_edge_is_warned_about(tmp_path: Path, capsys) -> None:
    grid = [_search(order, acc) for order, acc in [(1, 0.5), (2, 0.7), (4, 0.8), (6, 0.95)]]
    folder = _multirun(tmp_path, grid)
    assert main([str(folder)]) == 0  # the one varying metric is chosen without --metric
    out = capsys.readouterr().out
    assert "| **3** | **6** | **0.9500** | best |" in out
    assert "best recognition.efd.order=6 sits on the edge of its grid [1, 2, 4, 6]" in out
    assert (folder / "sweep.png").read_bytes().startswith(PNG)
    assert "best" in (folder / "sweep.csv").read_text().splitlines()[0]


def test_two_swept_keys_one_of_lists_are_plotted_per_other_value(tmp_path: Path) -> None:
    # As `dvc exp run -S` of a HOG size and of an EFD order gives them: each key's panel draws
    # one line per value of the other, a list among them.
    grid = [
        (
            [f"recognition.roi_hog.size_wh={json.dumps(size)}", f"recognition.efd.order={order}"],
            {"validation_accuracy": {"roi_hog": accuracy}},
        )
        for size, order, accuracy in [
            ([24, 48], 3, 0.99),
            ([32, 64], 3, 0.98),
            ([24, 48], 4, 0.97),
        ]
    ]
    folder = _multirun(tmp_path, grid)
    assert main([str(folder), "--metric", "search.validation_accuracy.roi_hog"]) == 0
    assert (folder / "sweep.png").read_bytes().startswith(PNG)
    assert (
        "| **0** | **3** | **[24, 48]** | **0.9900** | best |" in (folder / "sweep.md").read_text()
    )


def test_list_values_are_ordered_and_ties_reported(tmp_path: Path) -> None:
    sizes = [[16, 32], [24, 48], [32, 64], [40, 64]]
    grid = [
        (
            ["recognition.search.features=[roi_hog]", f"recognition.roi_hog.size_wh=[{w},{h}]"],
            {"validation_accuracy": {"roi_hog": acc}},
        )
        for (w, h), acc in zip(sizes, [0.9, 0.95, 0.95, 0.9], strict=True)
    ]
    summary = summarise(
        read_multirun(_multirun(tmp_path, grid)), "search.validation_accuracy.roi_hog"
    )
    assert summary.best == [1, 2]
    assert summary.warnings == ["2 trials tie for best (1, 2)"]


def test_a_grid_tied_end_to_end_has_no_edge_to_warn_about(tmp_path: Path) -> None:
    """Every trial ties: the metric is flat along the key, so no optimum lies beyond an edge."""
    folder = _multirun(tmp_path, [_search(order, 0.9) for order in (2, 3, 4)])
    summary = summarise(read_multirun(folder), "search.validation_accuracy.efd")
    assert summary.best == [0, 1, 2]
    assert summary.warnings == ["3 trials tie for best (0, 1, 2)"]
    # Tied at both edges but not in the middle: each edge is warned about once.
    folder = _multirun(tmp_path / "u", [_search(o, a) for o, a in [(2, 0.9), (3, 0.8), (4, 0.9)]])
    warnings = summarise(read_multirun(folder), "search.validation_accuracy.efd").warnings
    assert [w.split(" sits")[0] for w in warnings[1:]] == [
        "best recognition.efd.order=2",
        "best recognition.efd.order=4",
    ]


def test_errors_are_one_line(tmp_path: Path, capsys) -> None:
    assert main([str(tmp_path)]) == 1
    assert "not a Hydra multirun folder" in capsys.readouterr().err
    folder = _multirun(tmp_path / "m", [_search(1, 0.5), _search(2, 0.6)])
    assert main([str(folder), "--metric", "search.nope"]) == 1
    assert "candidates: ['search.validation_accuracy.efd']" in capsys.readouterr().err


def test_the_same_sweep_is_read_back_from_mlflow(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv("MLFLOW_TRACKING_URI", raising=False)
    uri = f"sqlite:///{tmp_path / 'mlflow.db'}"
    tracking = {"enabled": True, "uri": uri, "experiment": "rsn"}
    for sweep, accuracies in (("/old", [0.1, 0.2]), ("/new", [0.6, 0.9, 0.7])):
        for job, accuracy in enumerate(accuracies):
            tags = {
                "rsn.sweep_dir": sweep,
                "hydra.job.num": str(job),
                "rsn.overrides": f"recognition.efd.order={job + 1}",
            }
            with stage_run("recognize_search", {}, tracking, tags) as run:
                run.log_metrics({"search": {"validation_accuracy": {"efd": accuracy}}})
    trials = read_mlflow(uri, "rsn", "recognize_search", None)  # the latest sweep
    assert [t.overrides for t in trials] == [{"recognition.efd.order": k} for k in (1, 2, 3)]
    summary = summarise(trials, "search.validation_accuracy.efd")
    assert summary.best == [1] and summary.warnings == []
    assert len(read_mlflow(uri, "rsn", "recognize_search", "/old")) == 2


def _dvc_project(root: Path) -> Path:
    """A git + DVC project whose stage writes a declared metric and an undeclared report."""

    def sh(*command: str) -> None:
        subprocess.run(command, cwd=root, check=True, capture_output=True)

    root.mkdir()
    sh("git", "init", "-q")
    sh("git", "config", "user.email", "test@example.org")
    sh("git", "config", "user.name", "test")
    sh("dvc", "init", "-q")
    (root / "params.yaml").write_text("order: 3\n")
    (root / "score.py").write_text(
        "import json, os, yaml\n"
        "order = yaml.safe_load(open('params.yaml'))['order']\n"
        "os.makedirs('reports', exist_ok=True)\n"
        "json.dump({'accuracy': 0.5}, open('reports/headline.json', 'w'))\n"
        "search = {'validation': {'efd': 1 - abs(order - 4) / 10}}\n"
        "json.dump(search, open('reports/search.json', 'w'))\n"
    )
    (root / "dvc.yaml").write_text(
        yaml.safe_dump(
            {
                "stages": {
                    "score": {
                        "cmd": "python score.py",
                        "deps": ["score.py"],
                        "params": ["order"],
                        "outs": [
                            {"reports/headline.json": {"cache": False}},
                            {"reports/search.json": {"cache": False}},
                        ],
                    }
                },
                "metrics": ["reports/headline.json"],
            }
        )
    )
    sh("dvc", "repro", "-q")
    sh("git", "add", "-A")
    sh("git", "commit", "-qm", "baseline")
    for order in (2, 4, 6):
        sh("dvc", "exp", "run", "-q", "-S", f"order={order}")
    return root


def test_dvc_experiments_are_compared_on_a_report_metrics_leaves_out(tmp_path: Path) -> None:
    repo = _dvc_project(tmp_path / "project")
    trials = read_dvc_exps(repo, files=["reports/search.json"])
    by_order = {t.overrides["order"]: t.metrics for t in trials}
    assert sorted(by_order) == [2, 4, 6]
    assert {k: m["reports/search.json:validation.efd"] for k, m in by_order.items()} == {
        2: pytest.approx(0.8),
        4: pytest.approx(1.0),
        6: pytest.approx(0.8),
    }
    assert all(m["reports/headline.json:accuracy"] == 0.5 for m in by_order.values())
    summary = summarise(trials, "reports/search.json:validation.efd")
    assert [summary.table.loc[i, "order"] for i in summary.best] == [4]
    with pytest.raises(ValueError, match=r"reports/absent\.json: not in experiment commit"):
        read_dvc_exps(repo, files=["reports/absent.json"])
