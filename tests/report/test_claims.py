"""Stage claims: every verdict follows from the metrics by its rule, and changes with them."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
import yaml

from rsn.pipeline.config import CONF_DIR
from rsn.report import tables
from rsn.report.claims import KINDS, diagnosis_values, run
from rsn.report.metrics import lookup, read_metrics
from rsn.report.verdicts import NOT_REPRODUCED, REPRODUCED

LESS = {"<", "<="}


def _claims(cfg) -> list[dict]:
    return tables.load(cfg, "report_claims")["claims"]


def _use(cfg, claims: list[dict]) -> None:
    """Point ``paths.report_claims`` at a copy of the claims table holding `claims`."""
    rule = tables.load(cfg, "report_claims")["claims_rule"]
    path = Path(cfg.paths.reports) / "claims_table.yaml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump({"claims_rule": rule, "claims": claims}, sort_keys=False))
    cfg.paths.report_claims = str(path)


def _set(tree: dict, key: str, value) -> None:
    *parents, leaf = key.split(".")
    for part in parents:
        tree = tree.setdefault(part, {})
    tree[leaf] = value


def _evidence(claims: list[dict], *, holds: bool) -> dict[str, dict]:
    """Metrics trees under which every claim holds (or, with holds=False, fails)."""
    files: dict[str, dict] = {}
    for claim in claims:
        if claim["kind"] == "mechanism":
            for check in claim["checks"]:
                tree = files.setdefault(check.get("metrics", claim["metrics"]), {})
                below = (check["op"] in LESS) == holds
                if "than" in check:
                    _set(tree, check["than"], 10.0)
                    _set(tree, check["key"], 5.0 if below else 15.0)
                else:
                    _set(tree, check["key"], check["value"] + (-1.0 if below else 1.0))
            continue
        tree = files.setdefault(claim["metrics"], {})
        if isinstance(claim.get("n"), str):
            _set(tree, claim["n"], 100)
        if claim["kind"] == "level":
            paper, tolerance = claim["paper"], claim["tolerance"]
            worse = -3 if claim["better"] in ("higher", "none") else 3
            centre = paper if holds else paper + worse * tolerance
            _set(tree, claim["ours"], centre)
            _set(tree, claim["interval"], [centre - tolerance / 2, centre + tolerance / 2])
        else:
            margin = claim["margin"]
            difference = 2 * margin if holds else 0.0
            _set(tree, claim["ours"], difference)
            _set(tree, claim["interval"], [difference - margin / 2, difference + margin / 2])
            if claim.get("p"):
                _set(tree, claim["p"], 0.001 if holds else 0.5)
    for claim in claims:  # a file only a diagnosis reads exists, its values unmeasured
        for path, _ in diagnosis_values(claim).values():
            files.setdefault(path, {})
    return files


def _write(files: dict[str, dict]) -> None:
    for path, tree in files.items():
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        Path(path).write_text(json.dumps(tree))


@pytest.fixture
def cfg(compose_config, tmp_path: Path):
    return compose_config(f"paths.reports={tmp_path / 'reports'}", "tracking.enabled=false")


def test_every_claim_is_well_formed_and_its_metrics_file_a_dep_of_the_stage(cfg) -> None:
    stage = yaml.safe_load((CONF_DIR.parent / "dvc.yaml").read_text())["stages"]["claims"]
    assert "${paths.report_claims}" in stage["deps"] and "report.paper" in stage["params"]
    claims = _claims(cfg)
    assert len({claim["id"] for claim in claims}) == len(claims)
    for claim in claims:
        assert claim["kind"] in KINDS, claim["id"]
        assert claim["claim"] and claim["section"] and claim["test"], claim["id"]
        needed = {"level": ("paper", "ours", "interval", "better", "tolerance", "short"),
                  "ordering": ("paper", "ours", "interval", "margin"),
                  "mechanism": ("checks",)}[claim["kind"]]  # fmt: skip
        assert all(claim.get(key) is not None for key in needed), claim["id"]
    deps = {
        re.sub(r"\$\{paths\.(\w+)\}", lambda m: str(cfg.paths[m.group(1)]), dep)
        for dep in stage["deps"]
    }
    for claim in claims:
        paths = [check.get("metrics") for check in [claim, *claim.get("checks", [])]]
        paths += [path for path, _ in diagnosis_values(claim).values()]
        for path in paths:
            assert path is None or path in deps, f"claim {claim['id']}: {path} is no dep"


def test_every_verdict_follows_from_the_metrics_and_changes_with_them(cfg) -> None:
    claims = _claims(cfg)
    _write(_evidence(claims, holds=True))
    run(cfg)
    result = read_metrics(cfg.paths.claims)
    assert set(result["verdicts"].values()) == {REPRODUCED}, result["verdicts"]
    assert result["counts"][REPRODUCED] == len(claims)
    assert [row["id"] for row in result["claims"]] == [claim["id"] for claim in claims]
    assert Path(cfg.paths.claims_figure).read_bytes().startswith(b"\x89PNG\r\n\x1a\n")

    # Every interval now excludes the paper's value on the worse side (levels), every ordering
    # is tied within its margin, every mechanism check fails: every verdict must turn.
    _write(_evidence(claims, holds=False))
    run(cfg)
    turned = read_metrics(cfg.paths.claims)["verdicts"]
    assert set(turned.values()) == {NOT_REPRODUCED}, turned


def test_the_headline_holds_each_named_claims_number_and_the_counts(cfg) -> None:
    claims = _claims(cfg)
    _write(_evidence(claims, holds=True))
    run(cfg)
    rows = {row["id"]: row for row in read_metrics(cfg.paths.claims)["claims"]}
    named = {
        claim["headline"]: rows[claim["id"]]["ours"] for claim in claims if "headline" in claim
    }
    assert len(named) >= 5
    assert read_metrics(cfg.paths.headline) == named | {
        "reproduced": len(claims),
        "not_reproduced": 0,
        "inconclusive": 0,
    }


def test_a_headline_on_a_mechanism_is_refused(cfg) -> None:
    claims = _claims(cfg)
    mechanism = next(claim for claim in claims if claim["kind"] == "mechanism")
    mechanism["headline"] = "contact"
    _write(_evidence(claims, holds=True))
    _use(cfg, claims)
    with pytest.raises(ValueError, match="no single number for headline 'contact'"):
        run(cfg)


def test_a_missing_metrics_file_is_named(cfg) -> None:
    with pytest.raises(ValueError, match=r"metrics\.json: metrics file missing"):
        run(cfg)


def test_a_diagnosis_is_filled_from_the_metrics_and_only_when_the_claim_fails(cfg) -> None:
    claims = [{k: v for k, v in claim.items() if k != "diagnosis"} for claim in _claims(cfg)]
    level = next(claim for claim in claims if claim["kind"] == "level")
    level["diagnosis"] = {
        "text": "ours is {ours:.2f} on {n} samples",
        "values": {"ours": level["ours"], "n": {"metrics": level["metrics"], "key": level["n"]}},
    }
    _use(cfg, claims)

    _write(_evidence(claims, holds=False))
    run(cfg)
    rows = {row["id"]: row for row in read_metrics(cfg.paths.claims)["claims"]}
    paper, tolerance = level["paper"], level["tolerance"]
    worse = -3 if level["better"] in ("higher", "none") else 3
    assert (
        rows[level["id"]]["diagnosis"] == f"ours is {paper + worse * tolerance:.2f} on 100 samples"
    )
    assert all(row["diagnosis"] is None for key, row in rows.items() if key != level["id"])

    _write(_evidence(claims, holds=True))
    run(cfg)
    assert read_metrics(cfg.paths.claims)["claims"][claims.index(level)]["diagnosis"] is None


def test_every_configured_diagnosis_fits_its_values(cfg) -> None:
    claims = _claims(cfg)
    files = _evidence(claims, holds=False)
    diagnosed = [claim for claim in claims if "diagnosis" in claim]
    assert diagnosed
    for claim in diagnosed:
        for path, key in diagnosis_values(claim).values():
            tree = files.setdefault(path, {})
            *parents, leaf = key.split(".")
            if lookup(tree, key) is not None:  # the claim's own evidence keeps its value
                continue
            parent = lookup(tree, ".".join(parents))
            if isinstance(parent, list) and len(parent) == 2:  # an interval read by its ends
                _set(tree, ".".join(parents), dict(zip(("low", "high"), parent, strict=True)))
                continue
            if leaf.isdigit():  # an interval's end: the list it indexes
                _set(tree, ".".join(parents), [1.25, 1.75])
            else:
                _set(tree, key, 1.5)
    _write(files)
    run(cfg)
    rows = {row["id"]: row for row in read_metrics(cfg.paths.claims)["claims"]}
    for claim in diagnosed:
        text = rows[claim["id"]]["diagnosis"]
        assert text and "was not measured" not in text and "{" not in text, (claim["id"], text)


def test_a_diagnosis_that_does_not_fit_its_values_is_named(cfg) -> None:
    claims = _claims(cfg)
    level = next(claim for claim in claims if claim["kind"] == "level")
    level["diagnosis"] = {"text": "ours is {missing}", "values": {"ours": level["ours"]}}
    _use(cfg, claims)
    _write(_evidence(claims, holds=False))
    with pytest.raises(ValueError, match=f"claim '{level['id']}': diagnosis text does not fit"):
        run(cfg)
