"""DVC stage ``report``: the paper's numbers beside ours (reports/REPORT.md, reports/index.html)."""

from rsn.pipeline.cli import stage_main
from rsn.report.report import run

if __name__ == "__main__":
    stage_main("report", run)
