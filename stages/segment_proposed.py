"""DVC stage ``segment_proposed``: mayo masks, patch features, codebooks per fold, pixel counts."""

from rsn.pipeline.cli import stage_main
from rsn.segmentation.segment_proposed import run

if __name__ == "__main__":
    stage_main("segment_proposed", run)
