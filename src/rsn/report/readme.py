"""The README's results table and its diagnoses, written from ``reports/claims.json`` by the
report's own renderer.

``python -m rsn.report.readme [README.md] [claims.json]`` replaces the lines between the markers
``<!-- claims:begin -->`` and ``<!-- claims:end -->`` with the claims table and the diagnosis of
every claim that does not hold (:func:`rsn.report.render.claims_diagnoses`), so that the README
and the report cannot disagree (a test checks that the committed README holds the table of the
committed claims file).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from rsn.io import write_text
from rsn.report.metrics import read_metrics
from rsn.report.render import DIAGNOSES_INTRO, claims_diagnoses, claims_table, markdown_table

BEGIN, END = "<!-- claims:begin -->", "<!-- claims:end -->"


def results_block(claims_path: str | Path) -> str:
    """The Markdown table of the claims in `claims_path` and their diagnoses, between the
    markers."""
    claims = read_metrics(claims_path)["claims"]
    diagnoses = claims_diagnoses(claims)
    why = ["", DIAGNOSES_INTRO, "", *(f"- {line}" for line in diagnoses)] if diagnoses else []
    return "\n".join([BEGIN, *markdown_table(*claims_table(claims)), *why, END])


def current_block(readme: str, *, name: str = "README.md") -> str:
    """The marked block of `readme` (markers included).

    Raises
    ------
    ValueError
        The markers are missing, repeated or out of order.
    """
    once = readme.count(BEGIN) == 1 and readme.count(END) == 1
    if not once or readme.index(BEGIN) > readme.index(END):
        raise ValueError(f"{name}: needs exactly one {BEGIN} ... {END} block")
    return readme[readme.index(BEGIN) : readme.index(END) + len(END)]


def update(readme_path: str | Path, claims_path: str | Path) -> bool:
    """Rewrite the results block of `readme_path`; return whether it changed."""
    readme = Path(readme_path).read_text(encoding="utf-8")
    old, new = current_block(readme, name=str(readme_path)), results_block(claims_path)
    if old == new:
        return False
    write_text(readme_path, readme.replace(old, new))
    return True


def main(argv: list[str] | None = None) -> None:
    """Command line: ``python -m rsn.report.readme [README] [CLAIMS]``."""
    parser = argparse.ArgumentParser(description="Write the README's results table from claims.")
    parser.add_argument("readme", nargs="?", default="README.md")
    parser.add_argument("claims", nargs="?", default="reports/claims.json")
    args = parser.parse_args(argv)
    changed = update(args.readme, args.claims)
    print(f"{args.readme}: {'updated' if changed else 'already current'}")


if __name__ == "__main__":
    main()
