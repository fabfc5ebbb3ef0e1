"""DVC stage ``claims``: a verdict on every claim of the paper (reports/claims.json)."""

from rsn.pipeline.cli import stage_main
from rsn.report.claims import run

if __name__ == "__main__":
    stage_main("claims", run)
