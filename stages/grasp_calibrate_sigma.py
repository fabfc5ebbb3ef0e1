"""DVC stage ``grasp_calibrate_sigma``: see :mod:`rsn.grasp.calibrate_sigma`."""

from rsn.cli import stage_main
from rsn.grasp.calibrate_sigma import run

if __name__ == "__main__":
    stage_main("grasp_calibrate_sigma", run)
