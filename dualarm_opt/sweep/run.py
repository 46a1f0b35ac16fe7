"""Running a sweep on Dask: an embedded local cluster, or any cluster by its address.

Without a client or scheduler address, :func:`run_sweep` starts a
``distributed.LocalCluster`` of process workers (one thread each) and stops
it at the end. With ``scheduler="tcp://HOST:PORT"`` it connects to that
cluster (``dask scheduler`` / ``dask worker``, dask-jobqueue on SLURM or PBS,
Kubernetes) and only closes its own connection. Dask does the scheduling:
tasks of a lost worker are run again elsewhere. Each result is stored the
moment it arrives (:class:`~dualarm_opt.sweep.store.SweepStore`).
"""

from __future__ import annotations

import io
import logging
import time
import uuid
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from dualarm_opt.checks import usable_cores, worker_count
from dualarm_opt.exceptions import DualArmOptError, InvalidParameterError
from dualarm_opt.outputs import write_atomic
from dualarm_opt.sweep.maps import map_figures
from dualarm_opt.sweep.spec import SweepSpec, Task
from dualarm_opt.sweep.spec_file import load_sweep_spec
from dualarm_opt.sweep.store import RESULTS, SUMMARY, SweepStore
from dualarm_opt.sweep.task import TaskResult, run_tasks

#: How long to wait for a scheduler given by address [s].
CONNECT_TIMEOUT_S = 5
#: Dask settings of the local cluster: one BLAS thread, no eager malloc trim, no profiler.
LOCAL_CLUSTER_CONFIG = {
    "distributed.nanny.pre-spawn-environ": {"OMP_NUM_THREADS": 1, "MKL_NUM_THREADS": 1,
                                            "OPENBLAS_NUM_THREADS": 1},
    "distributed.worker.profile.enabled": False,
    "distributed.admin.system-monitor.interval": "5s",
    "distributed.worker.preload": ["dualarm_opt.sweep.task"],  # workers leave Ctrl-C to us
}


class SchedulerError(DualArmOptError):
    """The Dask scheduler cannot be reached, or no cluster could be started."""


@dataclass(frozen=True)
class SweepResult:
    """What :func:`run_sweep` did.

    Attributes
    ----------
    out_dir
        The output folder.
    n_tasks
        Tasks in the spec.
    n_run
        Tasks run now (the others were stored by an earlier run and skipped).
    n_failed
        Tasks whose status is ``failed``, of all ``n_tasks``.
    summary
        The rows of ``summary.csv``.
    files
        Every file written: results, summary and maps.
    time_s
        Wall-clock time [s], cluster start included.
    """

    out_dir: Path
    n_tasks: int
    n_run: int
    n_failed: int
    summary: tuple[dict[str, Any], ...]
    files: tuple[Path, ...]
    time_s: float

    @property
    def n_skipped(self) -> int:
        """Tasks found stored and not run again."""
        return self.n_tasks - self.n_run


@contextmanager
def connect(client: Any = None, scheduler: str | None = None,
            workers: int | None = None) -> Iterator[Any]:
    """A Dask client: the one given, one connected to ``scheduler``, or a local cluster's.

    Only what this function started is stopped at the end: a local cluster is
    shut down, a cluster given by address is left running.
    """
    n = _local_workers(client, scheduler, workers)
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


def _local_workers(client: Any, scheduler: str | None, workers: int | None) -> int:
    """The local cluster's size (checked), or an error when a cluster is given as well."""
    if (client is not None or scheduler is not None) and workers is not None:
        raise InvalidParameterError("workers sets the local cluster's size; a cluster given by "
                                    "client or scheduler address has its own workers")
    return worker_count(workers if workers is not None else usable_cores())


def _lost(task: Task, exc: BaseException) -> TaskResult:
    """A task the cluster could not finish (for example its workers kept dying)."""
    return TaskResult(task, "failed", f"{type(exc).__name__}: {exc}", 0.0, (), persistent=False)


def run_sweep(
    spec: SweepSpec | str | Path,
    out_dir: str | Path = "sweep-results",
    client: Any = None,
    *,
    scheduler: str | None = None,
    workers: int | None = None,
    resume: bool = False,
    progress: Callable[[TaskResult], None] | None = None,
    on_start: Callable[[int, int], None] | None = None,
) -> SweepResult:
    """Run every task of a sweep on Dask and write its results into ``out_dir``.

    Parameters
    ----------
    spec
        A :class:`.SweepSpec` or the path of a spec file (TOML).
    out_dir
        Output folder (see :mod:`dualarm_opt.sweep.store` for its layout);
        default ``sweep-results`` in the working folder.
    client
        A ``distributed.Client`` to use (left open).
    scheduler
        Else the address of a running scheduler, ``tcp://HOST:PORT``.
    workers
        Else the local cluster's worker processes (default: the cores).
    resume
        Skip the tasks whose results ``out_dir`` already holds.
    progress
        Called with each task's result as it arrives.
    on_start
        Called once with the number of tasks and of those to run, before any runs.
    """
    start = time.perf_counter()
    _local_workers(client, scheduler, workers)  # before anything is read or started
    if not isinstance(spec, SweepSpec | str | Path):
        raise InvalidParameterError(f"spec must be a SweepSpec or the path of a spec file, got "
                                    f"{type(spec).__name__}")
    spec = spec if isinstance(spec, SweepSpec) else load_sweep_spec(spec)
    tasks = spec.tasks()
    store = SweepStore(out_dir, spec, resume=resume)
    done = store.done()
    todo = [t for t in tasks if t.key not in done]
    if on_start is not None:
        on_start(len(tasks), len(todo))
    lost: list[TaskResult] = []
    if todo:
        with connect(client, scheduler, workers) as dask_client:
            store.create()
            lost = _run(dask_client, todo, store, progress)
    store.create()
    summary = store.finish(tasks, lost)
    files = [store.out / RESULTS, store.out / SUMMARY, *_write_maps(spec, summary, store.out)]
    failed = sum(1 for t in {r["task"]: r["status"] for r in summary}.values() if t != "ok")
    return SweepResult(store.out, len(tasks), len(todo), failed, tuple(summary), tuple(files),
                       time.perf_counter() - start)


def _run(client: Any, todo: list[Task], store: SweepStore,
         progress: Callable[[TaskResult], None] | None) -> list[TaskResult]:
    """Submit every task, store each result as it arrives; return the cluster's failures."""
    from distributed import as_completed

    token = uuid.uuid4().hex[:8]
    chunks = [[todo[i] for i in part] for part in chunk_ranges(len(todo), client)]
    futures = {client.submit(run_tasks, chunk, key=f"dualarm-opt-{chunk[0].key}-{token}",
                             pure=False): chunk for chunk in chunks}
    lost = []
    try:
        for future in as_completed(futures):
            chunk = futures[future]
            try:
                results = future.result()
            except Exception as exc:
                results = [_lost(task, exc) for task in chunk]
                lost += results
            future.release()
            for result in results:
                store.add(result)
                if progress is not None:
                    progress(result)
    finally:
        client.cancel([f for f in futures if not f.done()])
    return lost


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


def _write_maps(spec: SweepSpec, summary: list[dict[str, Any]], out: Path) -> list[Path]:
    paths = []
    for name, figure in map_figures(spec, summary, store_labels(out)).items():
        buffer = io.BytesIO()
        figure.savefig(buffer, format="png", dpi=100)
        paths.append(write_atomic(out / name, buffer.getvalue()))
    return paths


def store_labels(out: Path) -> dict[str, str]:
    """Scheme labels by joints text, from the results file."""
    import pyarrow.parquet as pq

    table = pq.read_table(out / RESULTS, columns=["joints", "labels"])
    return {j: lab for j, lab in zip(table["joints"].to_pylist(), table["labels"].to_pylist(),
                                     strict=True) if j is not None}
