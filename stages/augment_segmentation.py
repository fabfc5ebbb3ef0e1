"""DVC stage ``augment_segmentation``: the augmented segmentation set (see rsn.augment)."""

from rsn.augment import run_segmentation
from rsn.cli import stage_main

if __name__ == "__main__":
    stage_main("augment_segmentation", run_segmentation)
