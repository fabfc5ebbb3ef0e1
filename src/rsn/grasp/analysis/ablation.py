"""The realism ablation: OLG and RG success with each change to the rig alone and together.

Each arm is one run of stage ``grasp_simulate`` under its overrides (a Hydra run writes its
trial table under its job folder; ``docs/grasping.md``, "The realism ablation"). Every arm sees the
same powered-study scenes (the layouts and the hand-eye error are seeded by scene, not by the camera
or the arm), so arms are compared pair by pair: per arm, RG against OLG (Newcombe's interval, exact
one-sided McNemar), and each arm's OLG and RG against the first arm's on the same scenes (the
change's effect, McNemar on whether the change lowers success).

Run ``python -m rsn.grasp.analysis.ablation NAME=TRIALS_CSV [NAME=TRIALS_CSV ...] --out TABLE.json``
(the first arm is the reference); it prints a markdown table.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import pandas as pd

from rsn.grasp.analysis.comparison import paired_comparison

ABLATED = ("olg", "rg")  # the protocols each arm of the ablation reports


def ablation(arms: dict[str, pd.DataFrame], *, confidence: float = 0.95) -> dict:
    """The ablation table of `arms` (name -> the rig's trial table, ``paths.grasp_trials``).

    Returns
    -------
    dict
        Per arm: ``n`` paired scenes, ``olg`` and ``rg`` (``rate``, ``ci``), ``rg_minus_olg``
        (and ``_ci``), ``mcnemar_p``; for every arm after the first, ``against_first``: per
        protocol the change in success (``difference``, ``ci``, ``mcnemar_p`` that the first
        arm succeeds more often).
    """
    if not arms:
        raise ValueError("ablation: no arms")
    powered = {name: _powered(name, table) for name, table in arms.items()}
    first = next(iter(powered))
    out = {}
    for name, rows in powered.items():
        headline, _ = paired_comparison(rows, confidence=confidence, protocols=("rg", "olg"))
        success = headline["success"]
        out[name] = {
            "n": headline["n_per_protocol"],
            **{p: {"rate": success[p]["rate"], "ci": success[p]["ci"]} for p in ABLATED},
            "rg_minus_olg": success["rg_minus_olg"],
            "rg_minus_olg_ci": success["rg_minus_olg_ci"],
            "mcnemar_p": headline["mcnemar_p"],
        }
        if name != first:
            out[name]["against_first"] = {
                p: _against(powered[first], rows, p, confidence=confidence) for p in ABLATED
            }
    return out


def _powered(name: str, table: pd.DataFrame) -> pd.DataFrame:
    needed = {
        "study",
        "protocol",
        "instrument",
        "scene",
        "batch",
        "added_angle_deg",
        "n_picked",
        "true_pose",
        "misalignment_deg",
        "failure",
    }
    missing = needed - set(table.columns)
    if missing:
        raise ValueError(f"arm {name!r}: the trial table has no {', '.join(sorted(missing))}")
    rows = table[(table["study"] == "powered") & table["protocol"].isin(ABLATED)].copy()
    if rows.empty:
        raise ValueError(f"arm {name!r}: no powered-study trials of {', '.join(ABLATED)}")
    rows["success"] = rows["n_picked"] >= 1
    rows["false_alarm"] = rows["n_picked"] >= 2
    rows["pose_class"] = rows["true_pose"]
    return rows


def _against(reference: pd.DataFrame, arm: pd.DataFrame, protocol: str, *, confidence) -> dict:
    # The same protocol under two arms, paired by scene: relabel the arms as the pair compared.
    both = pd.concat(
        [
            reference[reference["protocol"] == protocol].assign(protocol="reference"),
            arm[arm["protocol"] == protocol].assign(protocol="arm"),
        ]
    )
    headline, _ = paired_comparison(both, confidence=confidence, protocols=("reference", "arm"))
    success = headline["success"]
    return {
        "difference": -success["reference_minus_arm"],
        "ci": {
            "low": -success["reference_minus_arm_ci"]["high"],
            "high": -success["reference_minus_arm_ci"]["low"],
        },
        "mcnemar_p": headline["mcnemar_p"],
    }


def markdown(table: dict) -> str:
    """`table` (:func:`ablation`) as a markdown table, rates with their 95 % intervals."""

    def rate(block: dict) -> str:
        return f"{block['rate']:.3f} [{block['ci']['low']:.3f}, {block['ci']['high']:.3f}]"

    def change(block: dict | None) -> str:
        if block is None:
            return "—"
        ci = block["ci"]
        return (
            f"{block['difference']:+.3f} [{ci['low']:+.3f}, {ci['high']:+.3f}],"
            f" p {block['mcnemar_p']:.2g}"
        )

    lines = [
        "| arm | n | OLG | RG | RG − OLG (McNemar p) | OLG vs first arm | RG vs first arm |",
        "|---|---|---|---|---|---|---|",
    ]
    for name, row in table.items():
        against = row.get("against_first", {})
        ci = row["rg_minus_olg_ci"]
        lines.append(
            f"| {name} | {row['n']} | {rate(row['olg'])} | {rate(row['rg'])} |"
            f" {row['rg_minus_olg']:+.3f} [{ci['low']:+.3f}, {ci['high']:+.3f}],"
            f" p {row['mcnemar_p']:.2g} | {change(against.get('olg'))} |"
            f" {change(against.get('rg'))} |"
        )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("arms", nargs="+", metavar="NAME=TRIALS_CSV")
    parser.add_argument("--out", type=Path, help="also write the table as JSON here")
    args = parser.parse_args(argv)
    arms = {}
    for arm in args.arms:
        name, sep, path = arm.partition("=")
        if not sep or not name or not path:
            parser.error(f"{arm!r}: expected NAME=TRIALS_CSV")
        if not Path(path).is_file():
            parser.error(f"{path}: no such trial table (arm {name!r})")
        arms[name] = pd.read_csv(path)
    table = ablation(arms)
    if args.out:
        args.out.write_text(json.dumps(table, indent=2, sort_keys=True) + "\n", encoding="utf-8")
    print(markdown(table))


if __name__ == "__main__":
    main()
