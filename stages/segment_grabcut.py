"""DVC stage ``segment_grabcut``: the grabCut baseline on the baseline frames."""

from rsn.cli import stage_main
from rsn.segmentation.baseline_runs import run_grabcut as run

if __name__ == "__main__":
    stage_main("segment_grabcut", run)
