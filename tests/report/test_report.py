"""The report's numbers are the metrics files' numbers, in Markdown and in HTML."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
import yaml

from rsn.report import tables
from rsn.report.metrics import lookup
from rsn.report.provenance import stage_table
from rsn.report.render import format_number
from rsn.report.report import run

CLAIM = {
    "id": "level",
    "claim": "The proposed segmentation reaches max F1 0.90",
    "section": "Segmentation",
    "kind": "level",
    "paper": 0.9,
    "ours": 0.884,
    "interval": [0.861, 0.905],
    "n": 60,
    "test": "bootstrap",
    "p": None,
    "verdict": "reproduced",
    "reason": "holds",
    "samples_to_decide": None,
}


@pytest.fixture
def cfg(compose_config, tmp_path: Path):
    """The composed config, outputs under tmp_path, with a one-claim claims.json."""
    cfg = compose_config(
        f"paths.reports={tmp_path / 'reports'}",
        "tracking.enabled=false",
    )
    Path(cfg.paths.claims).parent.mkdir(parents=True, exist_ok=True)
    Path(cfg.paths.claims).write_text(json.dumps({"claims": [CLAIM]}))
    Path(cfg.paths.claims_figure).parent.mkdir(parents=True, exist_ok=True)
    Path(cfg.paths.claims_figure).write_bytes(b"\x89PNG\r\n\x1a\n claims")
    return cfg


def _write_metrics(cfg, generator: np.random.Generator) -> dict[str, float]:
    """Give every key the report reads a random value; return label -> value."""
    expected = {}
    for experiment in tables.load(cfg, "report_experiments")["experiments"]:
        tree: dict = {}
        for row in experiment["rows"]:
            for key in (row["key"], row.get("spread")):
                if key:
                    node = tree
                    *parents, leaf = key.split(".")
                    for part in parents:
                        node = node.setdefault(part, {})
                    node[leaf] = float(generator.uniform(0.01, 0.99))
            expected[row["label"]] = lookup(tree, row["key"])
        Path(experiment["metrics"]).parent.mkdir(parents=True, exist_ok=True)
        Path(experiment["metrics"]).write_text(json.dumps(tree))
    return expected


def _figures(cfg, figures: list[dict]) -> None:
    """Point ``paths.report_figures`` at a figure list holding `figures`."""
    claims_figure = tables.load(cfg, "report_figures")["claims_figure"]
    path = Path(cfg.paths.reports) / "figures_table.yaml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump({"figures": figures, "claims_figure": claims_figure}))
    cfg.paths.report_figures = str(path)


def test_every_reported_number_is_the_metrics_files_number(cfg, tmp_path: Path) -> None:
    _figures(cfg, [])
    expected = _write_metrics(cfg, np.random.default_rng(3))
    run(cfg)
    markdown = Path(cfg.paths.report_md).read_text()
    page = Path(cfg.paths.report_html).read_text()
    for label, value in expected.items():
        match = re.search(rf"^\| {re.escape(label)} \| [^|]+ \| ([0-9.]+)", markdown, re.M)
        assert match, label
        assert match.group(1) == format_number(value)
        assert float(match.group(1)) == pytest.approx(value, abs=5e-4)
        assert f"<td>{label}</td>".replace("'", "&#x27;") in page


def test_the_claims_table_comes_first(cfg, tmp_path: Path) -> None:
    _figures(cfg, [])
    _write_metrics(cfg, np.random.default_rng(5))
    run(cfg)
    markdown = Path(cfg.paths.report_md).read_text()
    row = "| The proposed segmentation reaches max F1 0.90 | Segmentation | 0.900 | 0.884 [0.861, "
    assert row in markdown
    assert markdown.index(row) < markdown.index("## Instrument pack segmentation")
    assert (
        "<td class='verdict reproduced'>reproduced</td>" in Path(cfg.paths.report_html).read_text()
    )


def test_the_claims_figure_comes_first_and_a_missing_one_is_an_error(cfg) -> None:
    _figures(cfg, [])
    _write_metrics(cfg, np.random.default_rng(6))
    run(cfg)
    markdown = Path(cfg.paths.report_md).read_text()
    page = Path(cfg.paths.report_html).read_text()
    assert markdown.index("![Figure C](figures/claims.png)") < markdown.index("## The paper's")
    assert markdown.index("# Finding a Needle") < markdown.index("### Figure C: ")
    image = "<img alt='Figure C' src='data:image/png;base64,"
    assert page.index("<h1>") < page.index(image) < page.index("<h2>")
    Path(cfg.paths.claims_figure).unlink()
    with pytest.raises(ValueError, match=r"figures missing .*claims\.png"):
        run(cfg)


def test_a_failed_claims_diagnosis_follows_the_claims_table(cfg, tmp_path: Path) -> None:
    failed = {**CLAIM, "verdict": "not reproduced", "diagnosis": "the folds are too small <3"}
    Path(cfg.paths.claims).write_text(json.dumps({"claims": [failed]}))
    _figures(cfg, [])
    _write_metrics(cfg, np.random.default_rng(5))
    run(cfg)
    markdown = Path(cfg.paths.report_md).read_text()
    line = "- The proposed segmentation reaches max F1 0.90 (not reproduced): the folds are too"
    assert markdown.index("| The proposed segmentation") < markdown.index(line)
    assert markdown.index(line) < markdown.index("## Instrument pack segmentation")
    assert (
        "(not reproduced): the folds are too small &lt;3</li></ul>"
        in Path(cfg.paths.report_html).read_text()
    )


def test_figures_are_embedded_and_a_missing_one_is_an_error(cfg, tmp_path: Path) -> None:
    _write_metrics(cfg, np.random.default_rng(4))
    png = tmp_path / "f.png"
    png.write_bytes(b"\x89PNG\r\n\x1a\n fake")
    _figures(cfg, [{"number": 4, "title": "t", "caption": "c", "config": "x", "path": str(png)}])
    run(cfg)
    assert "data:image/png;base64," in Path(cfg.paths.report_html).read_text()
    assert "![Figure 4](../f.png)" in Path(cfg.paths.report_md).read_text()
    png.unlink()
    with pytest.raises(ValueError, match="figures missing"):
        run(cfg)


def test_a_missing_metrics_file_is_named(cfg, tmp_path: Path) -> None:
    with pytest.raises(ValueError, match=r"metrics\.json: metrics file missing"):
        run(cfg)


def test_number_formatting() -> None:
    assert format_number(0.9) == "0.900" and format_number(480) == "480"
    assert format_number(-0.0123, signed=True) == "-0.012" and format_number(None) == "—"


def test_lookup_walks_mappings_and_lists() -> None:
    tree = {"a": {"ci": [0.1, 0.9], "n": 3}}
    assert lookup(tree, "a.ci.1") == 0.9 and lookup(tree, "a.n") == 3
    assert lookup(tree, "a.ci.2") is None and lookup(tree, "a.ci.x") is None
    assert lookup(tree, "a.n.0") is None and lookup(tree, "b") is None


def test_the_stage_table_takes_the_run_that_wrote_the_workspace(tmp_path: Path, monkeypatch):
    import mlflow

    uri = f"sqlite:///{tmp_path / 'mlflow.db'}"
    monkeypatch.delenv("MLFLOW_TRACKING_URI", raising=False)
    client = mlflow.MlflowClient(uri)
    experiment = client.create_experiment("rsn")
    workspace = client.create_run(experiment, tags={"dvc.stage": "grasp_simulate"})
    client.log_metric(workspace.info.run_id, "wall_time_s", 300.0)
    client.set_terminated(workspace.info.run_id)
    hydra = client.create_run(
        experiment, tags={"dvc.stage": "grasp_simulate", "rsn.output_dir": str(tmp_path / "job")}
    )
    client.log_metric(hydra.info.run_id, "wall_time_s", 900.0)
    client.set_terminated(hydra.info.run_id)
    dvc_yaml = tmp_path / "dvc.yaml"
    dvc_yaml.write_text("stages:\n  grasp_simulate: {cmd: x}\n  report: {cmd: y}\n")
    monkeypatch.chdir(tmp_path)
    rows = stage_table(dvc_yaml, {"enabled": True, "uri": uri, "experiment": "rsn"})
    assert rows == [
        {
            "stage": "grasp_simulate",
            "dvc_out_md5": "—",
            "mlflow_run": workspace.info.run_id,
            "wall_time_s": format_number(300.0),
        }
    ]
