"""DVC stage ``grasp_tray``: see :mod:`rsn.grasp.grasp_tray`."""

from rsn.cli import stage_main
from rsn.grasp.grasp_tray import run

if __name__ == "__main__":
    stage_main("grasp_tray", run)
