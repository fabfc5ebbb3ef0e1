"""DVC stage ``grasp_check_logs``: see :mod:`rsn.grasp.grasp_check_logs`."""

from rsn.grasp.grasp_check_logs import run
from rsn.pipeline.cli import stage_main

if __name__ == "__main__":
    stage_main("grasp_check_logs", run)
