"""DVC stage ``augment_segmentation``: the segmentation set (rsn.augment.augment_segmentation)."""

from rsn.augment.augment_segmentation import run
from rsn.pipeline.cli import stage_main

if __name__ == "__main__":
    stage_main("augment_segmentation", run)
