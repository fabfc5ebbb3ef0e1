"""DVC stage ``segment_grabcut``: the grabCut baseline on the baseline frames."""

from rsn.pipeline.cli import stage_main
from rsn.segmentation.segment_grabcut import run

if __name__ == "__main__":
    stage_main("segment_grabcut", run)
