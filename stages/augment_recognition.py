"""DVC stage ``augment_recognition``: the recognition sets (rsn.augment.augment_recognition)."""

from rsn.augment.augment_recognition import run
from rsn.pipeline.cli import stage_main

if __name__ == "__main__":
    stage_main("augment_recognition", run)
