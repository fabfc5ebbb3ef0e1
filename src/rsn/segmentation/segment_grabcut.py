"""Stage ``segment_grabcut``: the grabCut baseline on the compared frames.

Orchestration shared with the other baseline: :func:`rsn.segmentation.baseline_study.run_baseline`
(outputs in ``paths.segmentation_grabcut`` and ``paths.segmentation_reports/grabcut.json``).
"""

from __future__ import annotations

from typing import Any

from omegaconf import DictConfig

from rsn.segmentation.baseline_study import run_baseline


def run(cfg: DictConfig) -> dict[str, Any]:
    """Stage ``segment_grabcut`` (see the module docstring)."""
    return run_baseline(cfg, "grabcut")
