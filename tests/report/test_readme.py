"""The README's results table is the claims table of ``reports/claims.json``, marker to marker."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from rsn.report.readme import BEGIN, END, current_block, results_block, update

REPO = Path(__file__).resolve().parents[2]


def _claims_file(tmp_path: Path, verdict: str, diagnosis: str | None = None) -> Path:
    claim = {
        "id": "level",
        "claim": "The method reaches 0.90",
        "section": "Experiment",
        "paper": 0.9,
        "ours": 0.91,
        "interval": [0.88, 0.93],
        "test": "bootstrap",
        "p": None,
        "verdict": verdict,
        "diagnosis": diagnosis,
    }
    path = tmp_path / "claims.json"
    path.write_text(json.dumps({"claims": [claim], "verdicts": {"level": verdict}}))
    return path


def test_the_committed_readme_shows_the_committed_claims() -> None:
    readme = (REPO / "README.md").read_text(encoding="utf-8")
    assert current_block(readme) == results_block(REPO / "reports" / "claims.json"), (
        "README.md's results table is stale: run `python -m rsn.report.readme`"
    )


def test_update_rewrites_only_the_block_and_then_has_nothing_to_do(tmp_path: Path) -> None:
    readme = tmp_path / "README.md"
    readme.write_text(f"# Title\n\n{BEGIN}\nold table\n{END}\n\nThe rest.\n")
    claims = _claims_file(tmp_path, "reproduced")
    assert update(readme, claims) is True
    text = readme.read_text()
    assert text.startswith("# Title\n\n") and text.endswith("\n\nThe rest.\n")
    assert "old table" not in text and "reproduced" in text and "0.91" in text
    assert update(readme, claims) is False


def test_a_changed_verdict_changes_the_readme(tmp_path: Path) -> None:
    readme = tmp_path / "README.md"
    readme.write_text(f"{BEGIN}\n{END}\n")
    update(readme, _claims_file(tmp_path, "reproduced"))
    before = readme.read_text()
    update(readme, _claims_file(tmp_path, "not reproduced"))
    assert readme.read_text() != before and "not reproduced" in readme.read_text()


@pytest.mark.parametrize(
    "text", ["no markers", f"{BEGIN}\n{BEGIN}\n{END}", f"{END}\n{BEGIN}", f"{BEGIN} only"]
)
def test_missing_repeated_or_swapped_markers_are_an_error(text: str) -> None:
    with pytest.raises(ValueError, match="README.md: needs exactly one"):
        current_block(text)


def test_a_diagnosis_follows_the_table(tmp_path: Path) -> None:
    readme = tmp_path / "README.md"
    readme.write_text(f"{BEGIN}\n{END}\n")
    update(readme, _claims_file(tmp_path, "not reproduced", diagnosis="the camera is too clean"))
    block = current_block(readme.read_text())
    table_end = block.index("| The method reaches 0.90 |")
    line = "- The method reaches 0.90 (not reproduced): the camera is too clean"
    assert line in block and block.index(line) > table_end
