"""DVC stage ``segment_report``: PR curves, metrics and Figures 4, 5, 11 of the segmentation."""

from rsn.pipeline.cli import stage_main
from rsn.segmentation.segment_report import run

if __name__ == "__main__":
    stage_main("segment_report", run)
