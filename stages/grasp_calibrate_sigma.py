"""DVC stage ``grasp_calibrate_sigma``: see :mod:`rsn.grasp.grasp_calibrate_sigma`."""

from rsn.grasp.grasp_calibrate_sigma import run
from rsn.pipeline.cli import stage_main

if __name__ == "__main__":
    stage_main("grasp_calibrate_sigma", run)
