"""Where a stage's parallel loops run: `jobs` local processes, or a Dask cluster.

Every parallel loop in rsn is a joblib ``Parallel(n_jobs=jobs)`` over independent units (a
scene, a tray, a probe, a frame, a fold), each seeded by its own name (:mod:`rsn.seeding`) and
returned in input order, so where a unit runs never changes what the loop returns. The wrapper
(:func:`rsn.pipeline.cli.execute`) runs every stage inside :func:`executor`:

``executor.backend: loky`` (the default)
    joblib's own process pool of `jobs` workers; a fresh clone needs no cluster.
``executor.backend: dask``
    joblib's Dask backend (``joblib.parallel_config(backend="dask")``): each unit is a task of a
    ``distributed`` cluster, retried on another worker if its worker dies, with `jobs` tasks in
    flight. ``executor.address: local`` starts a ``LocalCluster`` of `jobs` single-threaded
    worker processes for the stage's lifetime; ``tcp://HOST:8786`` joins a scheduler started by
    hand or by ``dask-jobqueue`` (``docs/cluster.md``), whose workers must see the
    workspace at the same path and run the same code. The dashboard link is logged.

Workers started here inherit the stage's environment, so numpy's pinned SIMD dispatch
(:mod:`rsn`) holds on them; a remote worker must be started with ``NPY_DISABLE_CPU_FEATURES``
and ``OPENBLAS_CORETYPE`` set as :mod:`rsn` sets them (README) for its results to be
byte-identical.
"""

from __future__ import annotations

import logging
from collections.abc import Iterator, Mapping
from contextlib import ExitStack, contextmanager
from typing import Any

import joblib

log = logging.getLogger(__name__)
# How long joining a remote scheduler may take before the stage gives up (s).
CONNECT_TIMEOUT_S = 5


@contextmanager
def executor(cfg: Mapping[str, Any]) -> Iterator[Any]:
    """Run the parallel loops inside the block where ``cfg["executor"]`` says.

    Parameters
    ----------
    cfg : mapping
        The stage's view: ``executor`` (``backend``, ``address``) and ``jobs``.

    Yields
    ------
    distributed.Client or None
        The Dask client (its ``dashboard_link`` is logged), None under loky.

    Raises
    ------
    ValueError
        When the scheduler at ``executor.address`` does not answer within
        :data:`CONNECT_TIMEOUT_S`.
    """
    settings = cfg["executor"]
    if settings["backend"] == "loky":
        yield None
        return
    from distributed import Client, LocalCluster

    # The scheduler runs in this process: its per-connection INFO lines would bury the stage's.
    logging.getLogger("distributed").setLevel(logging.WARNING)
    address, jobs = settings["address"], int(cfg["jobs"])
    with ExitStack() as stack:
        if address == "local":
            cluster = stack.enter_context(
                LocalCluster(
                    n_workers=jobs,
                    threads_per_worker=1,
                    processes=True,
                    dashboard_address=":0",
                    silence_logs=logging.WARNING,
                )
            )
            client = stack.enter_context(Client(cluster))
        else:
            try:
                client = stack.enter_context(Client(address, timeout=CONNECT_TIMEOUT_S))
            except OSError as error:
                raise ValueError(
                    f"executor.address={address}: no Dask scheduler answers ({error}); start one"
                    " (dask scheduler) or set executor.backend=loky"
                ) from None
        workers = len(client.scheduler_info()["workers"])
        log.info("dask: %d workers, dashboard %s", workers, client.dashboard_link)
        with joblib.parallel_config(backend="dask"):
            yield client
