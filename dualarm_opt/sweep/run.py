"""Running a sweep on Dask: an embedded local cluster, or any cluster by its address.

Without a client or scheduler address, :func:`run_sweep` starts a
``distributed.LocalCluster`` of process workers (one thread each) and stops
it at the end. With ``scheduler="tcp://HOST:PORT"`` it connects to that
cluster (``dask scheduler`` / ``dask worker``, dask-jobqueue on SLURM or PBS,
Kubernetes) and only closes its own connection. Dask does the scheduling:
tasks of a lost worker are run again elsewhere. Each result is stored the
moment it arrives (:class:`~dualarm_opt.sweep.store.SweepStore`); at the end come the
maps of the best scheme over the axes (:func:`map_figures`, drawn by
:func:`~dualarm_opt.figures.sweep.plot_sweep_map`).
"""

from __future__ import annotations

import io
import itertools
import re
import time
import uuid
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from matplotlib.figure import Figure

from dualarm_opt.cluster import chunk_ranges, connect, local_workers
from dualarm_opt.exceptions import InvalidParameterError
from dualarm_opt.figures.sweep import plot_sweep_map
from dualarm_opt.outputs import write_atomic
from dualarm_opt.sweep.spec import SweepSpec, Task
from dualarm_opt.sweep.spec_file import load_sweep_spec
from dualarm_opt.sweep.store import RESULTS, SUMMARY, SweepStore
from dualarm_opt.sweep.task import TaskResult, run_tasks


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
    local_workers(client, scheduler, workers)  # before anything is read or started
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


def _write_maps(spec: SweepSpec, summary: list[dict[str, Any]], out: Path) -> list[Path]:
    paths = []
    for name, figure in map_figures(spec, summary, store_labels(out)).items():
        buffer = io.BytesIO()
        figure.savefig(buffer, format="png", dpi=100)
        paths.append(write_atomic(out / name, buffer.getvalue()))
    return paths


def map_figures(spec: SweepSpec, summary: Sequence[Mapping[str, Any]],
                labels: Mapping[str, str]) -> dict[str, Figure]:
    """Every map a sweep writes, by file name.

    For each pair of axes (each axis alone when there is one), trajectory,
    solver and criterion, with the first seed and every other axis at its
    first value.
    """
    names = spec.axis_names
    pairs: list[tuple[str, str | None]] = (list(itertools.combinations(names, 2))
                                           if len(names) > 1 else [(n, None) for n in names])
    first = {name: values[0] for name, values in spec.axes}
    figures = {}
    for (x, y), trajectory, solver, criterion in itertools.product(
            pairs, spec.trajectories, spec.solvers, spec.criteria):
        select = {"trajectory": trajectory.name, "solver": solver, "seed": spec.seeds[0],
                  **{k: v for k, v in first.items() if k not in (x, y)}}
        stem = "_".join(_safe(p) for p in ("map", x, y or "", criterion, trajectory.name, solver)
                        if p)
        figures[f"{stem}.png"] = plot_sweep_map(summary, x, y, criterion, select, labels)
    return figures


def _safe(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "-", text)


def store_labels(out: Path) -> dict[str, str]:
    """Scheme labels by joints text, from the results file."""
    import pyarrow.parquet as pq

    table = pq.read_table(out / RESULTS, columns=["joints", "labels"])
    return {j: lab for j, lab in zip(table["joints"].to_pylist(), table["labels"].to_pylist(),
                                     strict=True) if j is not None}
