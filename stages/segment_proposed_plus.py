"""DVC stage ``segment_proposed_plus``: the smoothed-ratio variant, its candidate by inner CV."""

from rsn.pipeline.cli import stage_main
from rsn.segmentation.segment_proposed_plus import run

if __name__ == "__main__":
    stage_main("segment_proposed_plus", run)
