"""DVC stage ``grasp_pose_figure``: see :mod:`rsn.grasp.grasp_pose_figure`."""

from rsn.grasp.grasp_pose_figure import run
from rsn.pipeline.cli import stage_main

if __name__ == "__main__":
    stage_main("grasp_pose_figure", run)
