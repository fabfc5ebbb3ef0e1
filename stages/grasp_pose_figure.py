"""DVC stage ``grasp_pose_figure``: see :mod:`rsn.grasp.pose_figure`."""

from rsn.cli import stage_main
from rsn.grasp.pose_figure import run

if __name__ == "__main__":
    stage_main("grasp_pose_figure", run)
