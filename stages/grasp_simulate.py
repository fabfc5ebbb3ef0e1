"""DVC stage ``grasp_simulate``: see :mod:`rsn.grasp.simulate`."""

from rsn.cli import stage_main
from rsn.grasp.simulate import run

if __name__ == "__main__":
    stage_main("grasp_simulate", run)
