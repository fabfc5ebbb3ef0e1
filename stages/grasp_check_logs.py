"""DVC stage ``grasp_check_logs``: see :mod:`rsn.grasp.check_logs`."""

from rsn.cli import stage_main
from rsn.grasp.check_logs import run

if __name__ == "__main__":
    stage_main("grasp_check_logs", run)
