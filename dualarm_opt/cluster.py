"""The worker processes a command may start, and the Dask cluster a sweep or a design runs on.

:func:`worker_count` checks a number of worker processes (a selection's
process pool, a local Dask cluster) against the cores this process may use.

:func:`connect` gives a client: the one passed in, one connected to a
scheduler by address (``dask scheduler`` / ``dask worker``, dask-jobqueue on
SLURM or PBS, Kubernetes; only the connection is closed at the end), or an
embedded ``distributed.LocalCluster`` of process workers with one thread each,
stopped at the end. :func:`chunk_ranges` cuts a count of tasks into the
chunks that become Dask tasks. A local worker leaves Ctrl-C to the client
(:func:`dask_setup`).
"""

from __future__ import annotations

import logging
import os
import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from dualarm_opt.checks import positive_int
from dualarm_opt.exceptions import DualArmOptError, InvalidParameterError

#: How long to wait for a scheduler given by address [s].
CONNECT_TIMEOUT_S = 5
#: Dask settings of the local cluster: one BLAS thread, no eager malloc trim, no profiler.
LOCAL_CLUSTER_CONFIG = {
    "distributed.nanny.pre-spawn-environ": {"OMP_NUM_THREADS": 1, "MKL_NUM_THREADS": 1,
                                            "OPENBLAS_NUM_THREADS": 1},
    "distributed.worker.profile.enabled": False,
    "distributed.admin.system-monitor.interval": "5s",
    "distributed.worker.preload": ["dualarm_opt.cluster"],  # workers leave Ctrl-C to us
}


def usable_cores() -> int:
    """The CPU cores this process may run on (its affinity), at least 1."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def max_workers() -> int:
    """Most worker processes a local pool or cluster may start: the usable cores, at least 2.

    CPU-bound workers beyond the cores only compete for them (and thousands
    of processes exhaust the open-file limit); 2 are always allowed so that a
    study runs the same way on a 1-core machine.
    """
    return max(2, usable_cores())


def worker_count(value: object, name: str = "workers") -> int:
    """``value`` as a number of worker processes in [1, :func:`max_workers`]."""
    return positive_int(name, value, maximum=max_workers())


class SchedulerError(DualArmOptError):
    """The Dask scheduler cannot be reached, or no cluster could be started."""


@contextmanager
def connect(client: Any = None, scheduler: str | None = None,
            workers: int | None = None) -> Iterator[Any]:
    """A Dask client: the one given, one connected to ``scheduler``, or a local cluster's.

    Only what this function started is stopped at the end: a local cluster is
    shut down, a cluster given by address is left running.
    """
    n = local_workers(client, scheduler, workers)
    if client is not None:
        yield client
        return
    import dask
    from distributed import Client, LocalCluster

    if scheduler is not None:
        try:
            connected = Client(scheduler, timeout=CONNECT_TIMEOUT_S)
        except Exception as exc:
            raise SchedulerError(f"cannot reach the Dask scheduler at {scheduler}: "
                                 f"{type(exc).__name__}: {exc}") from None
        try:
            yield connected
        finally:
            connected.close()
        return
    with dask.config.set(LOCAL_CLUSTER_CONFIG):
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                               dashboard_address=":0", silence_logs=logging.CRITICAL)
    local = Client(cluster)
    try:
        yield local
    finally:
        local.close()
        cluster.close()


def local_workers(client: Any, scheduler: str | None, workers: int | None) -> int:
    """The local cluster's size (checked), or an error when a cluster is given as well."""
    if (client is not None or scheduler is not None) and workers is not None:
        raise InvalidParameterError("workers sets the local cluster's size; a cluster given by "
                                    "client or scheduler address has its own workers")
    return worker_count(workers if workers is not None else usable_cores())


#: Chunks of work per worker thread: enough to balance the load, few enough that the
#: scheduler's cost per Dask task (several milliseconds) stays small against the work.
CHUNKS_PER_THREAD = 4


def chunk_ranges(count: int, client: Any) -> list[range]:
    """``range(count)`` in consecutive chunks, about :data:`CHUNKS_PER_THREAD` per thread.

    One Dask task per chunk: a sweep's tasks, a design's starts or grid points.
    """
    threads = max(1, sum(client.nthreads().values()))
    size = max(1, -(-count // (CHUNKS_PER_THREAD * threads)))  # ceiling division
    return [range(a, min(a + size, count)) for a in range(0, count, size)]


def dask_setup(worker: Any) -> None:
    """Dask's preload hook, run as each local worker starts: Ctrl-C is the client's.

    A terminal sends SIGINT to every process of its foreground group, the
    workers included; the client process stops the cluster itself, so a
    worker ignores SIGINT instead of printing a traceback
    (:data:`LOCAL_CLUSTER_CONFIG` names this module).
    """
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.SIG_IGN)
