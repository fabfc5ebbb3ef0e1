"""DVC stage ``claims``: a verdict on every claim of the paper, from the metrics files.

Each claim is written once in ``conf/report/claims.yaml`` (``paths.report_claims``, a dep of the
stage and not a param, read by :mod:`rsn.report.tables`; its ``${report.paper.*}`` resolve
against the stage's params): what the paper says, its section, the paper's number(s), its kind
(level, ordering, mechanism; see :mod:`rsn.report.verdicts` for the rule of each) and where our
evidence sits in a metrics file (dotted keys). The stage looks the evidence up, applies the rule
and writes ``paths.claims``::

    {"claims": [{"id", "claim", "section", "kind", "paper", "ours", "interval", "n", "test",
                 "p", "verdict", "reason", "samples_to_decide", "diagnosis"}, ...],
     "verdicts": {id: verdict, ...},
     "counts": {"reproduced": k, "not reproduced": k, "inconclusive": k}}

(the list keeps the claims in the paper's order for the report and the README). A claim may
carry a ``diagnosis``: a sentence on why it does not hold here, whose numbers are looked up like
the evidence (``text`` with ``{name}`` or ``{name:.1f}`` fields, ``values`` naming each field's
dotted key, in the claim's metrics file or ``{metrics, key}``); it is written only when the
verdict is not *reproduced*, so no sentence outlives the result it explains. Then
``paths.headline``, the one file of ``dvc.yaml``'s ``metrics:``: the ``ours`` of every claim
that has a ``headline`` name, under that name, and the verdict counts::

    {"seg_max_f1": 0.867, ..., "reproduced": k, "not_reproduced": k, "inconclusive": k}

A few short keys (nine today), so that ``dvc metrics show`` and ``dvc exp show --md`` fit a
terminal; ``dvc metrics show reports/claims.json`` (or any metrics file) shows the detail. Last
``paths.claims_figure``: every level claim, ours with its interval against the paper's number
(:mod:`rsn.report.claims_figure`), atop the report.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from omegaconf import DictConfig

from rsn.io import write_json
from rsn.report import claims_figure, tables
from rsn.report.metrics import lookup, number, read_metrics
from rsn.report.verdicts import (
    INCONCLUSIVE,
    REPRODUCED,
    VERDICTS,
    Check,
    Verdict,
    level_verdict,
    mechanism_verdict,
    ordering_verdict,
)

KINDS = ("level", "ordering", "mechanism")


def judge(claim: Mapping[str, Any], read: Any) -> dict[str, Any]:
    """The verdict on one `claim` (an entry of the claims table), its evidence looked up by `read`.

    Parameters
    ----------
    claim : mapping
        One entry of ``claims`` in ``conf/report/claims.yaml``, resolved.
    read : callable
        ``read(path, key)`` gives the value at dotted `key` of the metrics file `path`, or None.

    Returns
    -------
    dict
        The claim's row of ``claims.json`` (module docstring).
    """
    kind = claim["kind"]
    if kind not in KINDS:
        raise ValueError(f"claim {claim['id']!r}: kind {kind!r} is not one of {KINDS}")
    path = claim.get("metrics")

    def evidence(key: str | float | None) -> float | None:
        # A number written in the claim itself, or the number at a key of the metrics file.
        return number(key if key is None or isinstance(key, int | float) else read(path, key))

    ours = interval = p = n = None
    if kind == "mechanism":
        checks = [
            Check(
                check["label"],
                number(read(check.get("metrics", path), check["key"])),
                check["op"],
                float(check["value"])
                if "value" in check
                else number(read(check.get("metrics", path), check["than"])),
            )
            for check in claim["checks"]
        ]
        if any(check.threshold is None for check in checks):
            verdict = Verdict(INCONCLUSIVE, "a comparison value was not measured")
        else:
            verdict = mechanism_verdict(checks)
        ours = {check.label: check.value for check in checks}
    else:
        ours = evidence(claim["ours"])
        interval = _pair(read(path, claim["interval"])) if claim.get("interval") else None
        n = evidence(claim.get("n"))
        n = int(n) if n is not None else None
        if kind == "level":
            verdict = level_verdict(
                float(claim["paper"]),
                ours,
                interval,
                better=claim["better"],
                tolerance=float(claim["tolerance"]),
                n=n,
            )
        else:
            p = evidence(claim.get("p"))
            verdict = ordering_verdict(
                ours,
                interval,
                p,
                margin=float(claim["margin"]),
                alpha=float(claim.get("alpha", 0.05)),
                n=n,
            )
    return {
        "id": claim["id"],
        "claim": claim["claim"],
        "section": claim["section"],
        "kind": kind,
        "paper": claim.get("paper"),
        "ours": ours,
        "interval": interval,
        "n": n,
        "test": claim["test"],
        "p": p,
        "verdict": verdict.verdict,
        "reason": verdict.reason,
        "samples_to_decide": verdict.samples_to_decide,
        "diagnosis": None if verdict.verdict == REPRODUCED else _diagnosis(claim, read),
    }


def diagnosis_values(claim: Mapping[str, Any]) -> dict[str, tuple[str | None, str]]:
    """Where each field of the claim's diagnosis is read: name -> (metrics file, dotted key);
    a bare key is in the claim's own metrics file, ``{metrics, key}`` names another."""
    values = claim.get("diagnosis", {}).get("values", {})
    return {
        name: (where.get("metrics", claim.get("metrics")), where["key"])
        if isinstance(where, Mapping)
        else (claim.get("metrics"), where)
        for name, where in values.items()
    }


def _diagnosis(claim: Mapping[str, Any], read: Any) -> str | None:
    # The claim's diagnosis sentence with its numbers filled in from the metrics files.
    diagnosis = claim.get("diagnosis")
    if diagnosis is None:
        return None
    values = {}
    for name, (path, key) in diagnosis_values(claim).items():
        value = number(read(path, key))
        if value is None:
            return f"{key} was not measured"
        values[name] = int(value) if float(value).is_integer() else value  # "250", not "250.0"
    try:
        return diagnosis["text"].format(**values)
    except (KeyError, ValueError, IndexError) as error:
        raise ValueError(
            f"claim {claim['id']!r}: diagnosis text does not fit its values ({error!r})"
        ) from None


def _pair(value: Any) -> list[float] | None:
    # An interval as [low, high] or as {"low", "high"} (the form dvc metrics show displays).
    if isinstance(value, dict):
        value = [value.get("low"), value.get("high")]
    if not isinstance(value, list | tuple) or len(value) != 2:
        return None
    pair = [number(v) for v in value]
    return None if None in pair else pair


class _Metrics:
    """Reads each metrics file once: ``read(path, key)``."""

    def __init__(self) -> None:
        self._files: dict[str, dict[str, Any]] = {}

    def __call__(self, path: str | None, key: str) -> Any:
        if path is None:
            raise ValueError(f"key {key!r}: the claim names no metrics file")
        if path not in self._files:
            self._files[path] = read_metrics(path)
        return lookup(self._files[path], key)


def run(cfg: DictConfig) -> dict[str, Any]:
    """Judge every claim of ``paths.report_claims``; write ``paths.claims``, ``paths.headline``
    and ``paths.claims_figure``."""
    claims = tables.load(cfg, "report_claims")["claims"]
    ids = [claim["id"] for claim in claims]
    duplicated = sorted({i for i in ids if ids.count(i) > 1})
    if duplicated:
        raise ValueError(f"report.claims: claim id(s) {duplicated} appear more than once")
    read = _Metrics()
    rows = [judge(claim, read) for claim in claims]
    counts = {verdict: sum(row["verdict"] == verdict for row in rows) for verdict in VERDICTS}
    write_json(
        cfg.paths.claims,
        {"claims": rows, "verdicts": {row["id"]: row["verdict"] for row in rows}, "counts": counts},
    )
    write_json(cfg.paths.headline, headline(claims, rows, counts))
    claims_figure.write(cfg.paths.claims_figure, rows, claims)
    return {
        "metrics": {"claims": len(rows), **counts},
        "artifacts": [cfg.paths.claims, cfg.paths.headline, cfg.paths.claims_figure],
    }


def headline(
    claims: list[Mapping[str, Any]], rows: list[dict[str, Any]], counts: Mapping[str, int]
) -> dict[str, Any]:
    """The headline file: each headline claim's ``ours`` under its name, then the counts.

    Raises
    ------
    ValueError
        When a headline name repeats or names a claim whose ``ours`` is not one number (a
        mechanism's checks).
    """
    named = [
        (claim["headline"], row)
        for claim, row in zip(claims, rows, strict=True)
        if "headline" in claim
    ]
    names = [name for name, _ in named]
    repeated = sorted({name for name in names if names.count(name) > 1})
    if repeated:
        raise ValueError(f"report.claims: headline name(s) {repeated} appear more than once")
    out: dict[str, Any] = {}
    for name, row in named:
        if row["ours"] is not None and not isinstance(row["ours"], int | float):
            raise ValueError(
                f"report.claims: claim {row['id']!r} ({row['kind']}) has no single number for "
                f"headline {name!r}; give headlines to level or ordering claims"
            )
        out[name] = row["ours"]
    return out | {verdict.replace(" ", "_"): count for verdict, count in counts.items()}
