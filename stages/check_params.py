"""DVC stage ``check_params``: see :mod:`rsn.pipeline.check_params`."""

from rsn.pipeline.check_params import run
from rsn.pipeline.cli import stage_main

if __name__ == "__main__":
    stage_main("check_params", run)
