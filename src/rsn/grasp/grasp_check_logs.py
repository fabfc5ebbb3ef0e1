"""DVC stage ``grasp_check_logs``: a real robot's force logs, validated before they are analysed.

With ``grasp.source = logs`` every ``*.csv`` file of ``grasp.logs`` is read and checked against
the trace format (:func:`rsn.grasp.analysis.traces.read_traces`); a bad file stops ``dvc repro``
here, with one line naming the file and what is wrong, before DVC removes ``grasp_analyse``'s last
good outputs (``cache: false``: nothing could restore them). With ``sim`` there is nothing to check:
the rig's traces are validated as it writes them.

Output, ``paths.grasp_logs_check``: ``{"source": "sim"}`` or ``{"source": "logs", "traces":
number of trace files}``.
"""

from __future__ import annotations

from typing import Any

from omegaconf import DictConfig

from rsn.grasp.analysis.traces import read_traces
from rsn.io import write_json


def run(cfg: DictConfig) -> dict[str, Any]:
    """Validate the logs of ``grasp.logs`` when ``grasp.source = logs``; write the summary.

    Raises
    ------
    ValueError
        Naming the folder or the file (and the row, column or value) that breaks the format.
    """
    summary: dict[str, Any] = {"source": cfg.grasp.source}
    if cfg.grasp.source == "logs":
        summary["traces"] = len(read_traces(cfg.grasp.logs))
    write_json(cfg.paths.grasp_logs_check, summary)
    return {"metrics": {key: value for key, value in summary.items() if key == "traces"}}
