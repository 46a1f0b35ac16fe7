"""Benchmark of design sweeps on Dask: throughput and overhead against direct studies.

A 16-task sweep (the paper robot, ``l3_mm`` x ``l2_mm`` on a 4 x 4 grid,
trajectory z0, exact, criterion Q) runs on a local cluster of 1 and of 2
worker processes. The same 16 studies also run directly, one after the
other, in this process (``select_scheme`` on a freshly built mechanism, as a
sweep task does). Printed per worker count: tasks per second and the
overhead per task, ``(T_tasks x workers - T_direct) / T_direct``, where
``T_tasks`` runs from the first submission to the last result stored: 0 when
the workers spend exactly the direct time. The fixed costs, cluster start-up
and the end of the sweep (gathering ``results.parquet`` and drawing the
maps), are timed apart, and the mean time of a task on its worker is
printed too: the workers share the IK solvers of the designs' common arm
chain (:class:`~dualarm_opt.solvers.SolverCache`), which a direct study
builds anew. Target (2-core machine): overhead <= 10 % at 2 workers for
tasks of >= 0.3 s.

That overhead charges the sweep for whatever two processes lose against
one on the machine (shared caches, memory bandwidth, a busy host), so the
same 16 studies also run directly in a plain pool of two processes
(``concurrent.futures``, single-threaded BLAS as on the Dask workers, 8
studies each, imports paid first), and the sweep's task phase is compared
with that pool's too: the part of the overhead that is Dask's and the
library's, not the machine's.

Usage: ``python benchmarks/bench_sweep.py [--repeat N]``
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from datetime import date
from multiprocessing import get_context
from pathlib import Path

from figures import record

from dualarm_opt.cluster import connect
from dualarm_opt.mechanism import build_mechanism, get_study_defaults
from dualarm_opt.paper.trajectories import paper_trajectory
from dualarm_opt.selection import select_scheme
from dualarm_opt.sweep import run_sweep, sweep_spec
from dualarm_opt.sweep.task import TaskResult

AXES = {"l3_mm": [200.0, 250.0, 300.0, 350.0], "l2_mm": [150.0, 175.0, 200.0, 225.0]}
SPEC = {"mechanism": "paper", "trajectories": ["z0"], "solvers": ["exact"], "seeds": [0],
        "criteria": ["q_paper"], "axes": AXES}


DESIGNS = [(l3, l2) for l3 in AXES["l3_mm"] for l2 in AXES["l2_mm"]]
SINGLE_THREADED = {"OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}


def studies(designs: list[tuple[float, float]]) -> None:
    """The direct studies of some designs (l3, l2) [mm], one after the other."""
    trajectory = paper_trajectory("z0")
    for l3, l2 in designs:
        select_scheme(build_mechanism("paper", {"l3_mm": l3, "l2_mm": l2}), trajectory,
                      solvers=("exact",), study_defaults=get_study_defaults("paper"))


def direct_s() -> float:
    """Wall time of the 16 studies run one after the other in this process [s]."""
    start = time.perf_counter()
    studies(DESIGNS)
    return time.perf_counter() - start


def _warm(_: int) -> None:
    """Pay a pool process's imports before the clock starts."""
    __import__("dualarm_opt.selection")


def pool_s(workers: int) -> float:
    """Wall time of the 16 studies split over a plain pool of processes, imports paid first.

    The processes are spawned with single-threaded BLAS in their environment,
    as the sweep's Dask workers are.
    """
    saved = {k: os.environ.get(k) for k in SINGLE_THREADED}
    os.environ.update(SINGLE_THREADED)
    try:
        with ProcessPoolExecutor(workers, mp_context=get_context("spawn")) as pool:
            list(pool.map(_warm, range(workers)))
            start = time.perf_counter()
            list(pool.map(studies, [DESIGNS[k::workers] for k in range(workers)]))
            return time.perf_counter() - start
    finally:
        for key, value in saved.items():
            if value is None:
                os.environ.pop(key, None)
            else:
                os.environ[key] = value


def sweep_s(workers: int) -> tuple[float, float, float, float]:
    """Cluster start-up, task phase, end of a sweep and mean task time on a worker [s]."""
    spec = sweep_spec(SPEC, Path("."))
    start = time.perf_counter()
    with connect(workers=workers) as client:  # the local cluster run_sweep starts
        client.wait_for_workers(workers)
        client.run(lambda: __import__("dualarm_opt.sweep.task"))  # imports paid at start-up
        started = time.perf_counter()
        last: list[float] = []
        on_worker: list[float] = []

        def arrived(result: TaskResult) -> None:
            last.append(time.perf_counter())
            on_worker.append(result.time_s)

        with tempfile.TemporaryDirectory() as out:
            run_sweep(spec, Path(out) / "sweep", client, progress=arrived)
        ended = time.perf_counter()
        return (started - start, last[-1] - started, ended - last[-1],
                statistics.mean(on_worker))


def main() -> None:
    parser = argparse.ArgumentParser(description="Time a 16-task sweep on Dask.")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    print(f"{date.today()}, {platform.machine()}, {platform.python_version()}")
    direct = statistics.median(direct_s() for _ in range(args.repeat))
    n = len(AXES["l3_mm"]) * len(AXES["l2_mm"])
    print(f"direct: {n} studies in {direct:.2f} s ({direct / n:.3f} s per task), median of "
          f"{args.repeat}")
    for workers in (1, 2):
        runs, pools = [], []
        for _ in range(args.repeat):  # interleaved, so a slow spell hits both alike
            runs.append(sweep_s(workers))
            pools.append(pool_s(workers))
        startup, tasks, end, task_s = (statistics.median(r[k] for r in runs) for k in range(4))
        pool = statistics.median(pools)
        overhead = (tasks * workers - direct) / direct
        against_pool = (tasks - pool) / pool
        target = " (target <= 10 %)" if workers == 2 else ""
        record(f"sweep overhead per task, {workers} worker(s)", 100 * overhead, "%",
               10.0 if workers == 2 else None)
        record(f"sweep task phase against a plain pool, {workers} worker(s)",
               100 * against_pool, "%", None)
        print(f"{workers} worker(s): tasks {tasks:.2f} s, {n / tasks:.2f} tasks/s, overhead per "
              f"task {100 * overhead:+.1f} %{target}; a task takes {task_s:.3f} s on its worker; "
              f"fixed: cluster start-up {startup:.1f} s, "
              f"results and maps {end:.2f} s (medians of {args.repeat}; task phases "
              f"{', '.join(f'{r[1]:.2f}' for r in runs)} s)")
        print(f"  plain pool of {workers} process(es): {pool:.2f} s for the {n} studies "
              f"({', '.join(f'{p:.2f}' for p in pools)} s); the sweep's task phase against "
              f"it: {100 * against_pool:+.1f} %; the pool against the direct run: "
              f"{100 * (pool * workers - direct) / direct:+.1f} %")


if __name__ == "__main__":
    main()
