"""DVC stage ``grasp_tray``: see :mod:`rsn.grasp.grasp_tray`."""

from rsn.grasp.grasp_tray import run
from rsn.pipeline.cli import stage_main

if __name__ == "__main__":
    stage_main("grasp_tray", run)
