"""DVC stage ``grasp_analyse``: see :mod:`rsn.grasp.grasp_analyse`."""

from rsn.grasp.grasp_analyse import run
from rsn.pipeline.cli import stage_main

if __name__ == "__main__":
    stage_main("grasp_analyse", run)
