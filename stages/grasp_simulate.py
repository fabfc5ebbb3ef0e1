"""DVC stage ``grasp_simulate``: see :mod:`rsn.grasp.grasp_simulate`."""

from rsn.grasp.grasp_simulate import run
from rsn.pipeline.cli import stage_main

if __name__ == "__main__":
    stage_main("grasp_simulate", run)
