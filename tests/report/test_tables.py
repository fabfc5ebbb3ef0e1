"""The report's tables are files of conf/ outside params.yaml, deps of the stages that read them,
resolved against the stage's configuration; a missing or broken one is one line naming it."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
import yaml

from rsn.pipeline import check_params
from rsn.pipeline.config import CONF_DIR, PARAMS
from rsn.report import tables

READERS = {"claims": ("report_claims",), "report": tuple(tables.TABLES)}


def test_params_yaml_holds_no_table_and_each_reader_lists_its_files() -> None:
    params = yaml.safe_load(PARAMS.read_text())
    assert not set(params["report"]) & {name for keys in tables.TABLES.values() for name in keys}
    defaults = yaml.safe_load((CONF_DIR / "report" / "paper.yaml").read_text())
    assert "defaults" not in defaults  # no table is composed into params.yaml
    stages = yaml.safe_load((CONF_DIR.parent / "dvc.yaml").read_text())["stages"]
    for stage, keys in READERS.items():
        for key in keys:
            assert f"${{paths.{key}}}" in stages[stage]["deps"], (stage, key)
            assert Path(params["paths"][key]).is_relative_to("conf"), key
    assert "src/rsn/report/tables.py" in stages["check_params"]["deps"]


def test_the_tables_resolve_against_the_composed_config(compose_config) -> None:
    cfg = compose_config("paths.reports=/elsewhere")
    loaded = tables.load(cfg, *tables.TABLES)
    assert set(loaded) == {name for keys in tables.TABLES.values() for name in keys}
    assert "${" not in yaml.safe_dump(loaded)
    level = next(claim for claim in loaded["claims"] if claim["id"] == "olg_success_level")
    assert level["paper"] == cfg.report.paper.grasping.success_rate.olg
    assert level["metrics"] == "/elsewhere/grasp/metrics.json"
    assert all(figure["path"].startswith("/elsewhere/") for figure in loaded["figures"])
    assert loaded["claims_figure"]["path"] == "/elsewhere/figures/claims.png"


def test_an_interpolation_into_an_unlisted_key_names_the_file(compose_config) -> None:
    cfg = compose_config()
    view = {"paths": dict(cfg.paths)}  # a stage that does not list report.paper
    with pytest.raises(ValueError, match=r"^conf/report/claims\.yaml: .*report\.paper"):
        tables.load(view, "report_claims")


@pytest.mark.parametrize(
    ("text", "error"),
    [
        (None, "no such file"),
        ("figures: [unclosed\n", "does not parse as YAML"),
        ("- a list\n", "must be a YAML mapping"),
        ("figure: []\n", r"holds \['figure'\]; .* must hold \['claims_figure', 'figures'\]"),
        ("claims_figure: {}\nfigures: {a: 1}\n", "figures must be a list"),
        ("claims_figure: {}\nfigures:\n  - {path: '${paths.nowhere}'}\n", "nowhere"),
    ],
)
def test_a_missing_or_broken_table_is_one_line_naming_it(
    compose_config, tmp_path: Path, text: str | None, error: str
) -> None:
    path = tmp_path / "figures.yaml"
    if text is not None:
        path.write_text(text)
    cfg = compose_config(f"paths.report_figures={path}", f"paths.reports={tmp_path}")
    with pytest.raises(ValueError, match=f"^{re.escape(str(path))}: .*{error}") as raised:
        tables.load(cfg, "report_figures")
    assert "\n" not in str(raised.value)
    # check_params, the first stage of dvc repro, stops on it before any output is removed.
    with pytest.raises(ValueError, match=f"^{re.escape(str(path))}: "):
        check_params.run(cfg)
    assert not Path(cfg.paths.params_check).exists()
