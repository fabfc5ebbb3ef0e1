"""DVC stage ``download``: the authors' dataset, fetched, unpacked safely and verified."""

from rsn.dataset.download import run
from rsn.pipeline.cli import stage_main

if __name__ == "__main__":
    stage_main("download", run)
