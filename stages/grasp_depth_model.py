"""DVC stage ``grasp_depth_model``: see :mod:`rsn.grasp.grasp_depth_model`."""

from rsn.grasp.grasp_depth_model import run
from rsn.pipeline.cli import stage_main

if __name__ == "__main__":
    stage_main("grasp_depth_model", run)
