"""DVC's views of the pipeline: ``dvc metrics show`` fits a (wide) terminal, and every output
can be restored where a clone or an experiment's temporary workspace needs it."""

from __future__ import annotations

import json
import re
import subprocess
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[1]
TERMINAL_COLUMNS = 200


def _leaves(tree: dict) -> int:
    return sum(_leaves(v) if isinstance(v, dict) else 1 for v in tree.values())


def test_the_metrics_list_names_the_headline_files_only() -> None:
    listed = yaml.safe_load((REPO / "dvc.yaml").read_text())["metrics"]
    assert listed == [
        "${paths.claims}",
        "${paths.segmentation_reports}/metrics.json",
        "${paths.recognition_reports}/metrics.json",
        "${paths.recognition_reports}/search.json",
        "${paths.recognition_reports}/robustness.json",
        "${paths.grasp_metrics}",
        "${paths.grasp_tray}",
    ]


def _uncached_outs() -> list[str]:
    params = yaml.safe_load((REPO / "params.yaml").read_text())["paths"]
    outs = []
    for stage in yaml.safe_load((REPO / "dvc.yaml").read_text())["stages"].values():
        for out in stage.get("outs", []):
            if isinstance(out, dict):
                ((template, options),) = out.items()
                if options.get("cache") is False:
                    outs.append(
                        re.sub(r"\$\{paths\.(\w+)\}", lambda m: params[m.group(1)], template)
                    )
    return outs


def test_every_uncached_output_is_one_git_can_carry() -> None:
    """An out with ``cache: false`` lives in git or nowhere: under a git-ignored folder (data/),
    a clone or ``dvc exp run --temp/--queue`` (a fresh checkout of the commit) lacks it and
    reruns its stage (segment_grabcut's per-frame memo did, in CI's queued-experiment test)."""
    outs = _uncached_outs()
    assert outs, "dvc.yaml has no uncached outs: this test reads the wrong file"
    ignored = subprocess.run(
        ["git", "check-ignore", "--no-index", *outs], cwd=REPO, capture_output=True, text=True
    ).stdout.split()
    assert ignored == [], f"uncached outs that git ignores: {ignored}"


def _sizes() -> str:
    params = yaml.safe_load((REPO / "params.yaml").read_text())["paths"]
    sizes = []
    for template in yaml.safe_load((REPO / "dvc.yaml").read_text())["metrics"]:
        path = REPO / re.sub(r"\$\{paths\.(\w+)\}", lambda m: params[m.group(1)], template)
        if path.is_file():
            sizes.append(f"{path.relative_to(REPO)}: {_leaves(json.loads(path.read_text()))}")
    return ", ".join(sizes)


@pytest.mark.xfail(
    strict=True,
    reason="until each package shrinks its headline file (keys per file: see the message); "
    "strict: remove this mark once it passes",
)
def test_dvc_metrics_show_fits_a_terminal() -> None:
    shown = subprocess.run(
        ["dvc", "metrics", "show"], cwd=REPO, capture_output=True, text=True, check=True
    ).stdout
    widest = max(len(line) for line in shown.splitlines())
    assert widest <= TERMINAL_COLUMNS, f"{widest} columns; leaves per file: {_sizes()}"
