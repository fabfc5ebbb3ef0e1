"""DVC stage ``grasp_sensing_bench``: see :mod:`rsn.grasp.grasp_sensing_bench`."""

from rsn.grasp.grasp_sensing_bench import run
from rsn.pipeline.cli import stage_main

if __name__ == "__main__":
    stage_main("grasp_sensing_bench", run)
