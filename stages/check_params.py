"""DVC stage ``check_params``: see :mod:`rsn.check_params`."""

from rsn.check_params import run
from rsn.cli import stage_main

if __name__ == "__main__":
    stage_main("check_params", run)
