"""DVC stage ``augment_recognition``: the augmented recognition set (see rsn.augment)."""

from rsn.augment import run_recognition
from rsn.cli import stage_main

if __name__ == "__main__":
    stage_main("augment_recognition", run_recognition)
