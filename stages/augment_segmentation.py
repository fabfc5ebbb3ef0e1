"""DVC stage ``augment_segmentation``: the segmentation set (rsn.augment_segmentation)."""

from rsn.augment_segmentation import run_segmentation
from rsn.cli import stage_main

if __name__ == "__main__":
    stage_main("augment_segmentation", run_segmentation)
