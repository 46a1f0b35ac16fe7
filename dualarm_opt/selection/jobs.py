"""The trajectory solves of a selection as jobs, run in this process or over worker processes.

Either way the results, and the error of the first failing job in job
order, do not depend on the number of workers or on which job finishes first.
"""

from __future__ import annotations

import multiprocessing
import signal
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from dualarm_opt.mechanism import Mechanism
from dualarm_opt.solvers import (
    LimbSolvers,
    TrajectoryIKResult,
    is_stochastic,
    make_limb_solvers,
    solve_trajectory,
)
from dualarm_opt.trajectory import Trajectory

#: One solved job: the trajectory IK and the solver's settings.
Solved = tuple[TrajectoryIKResult, dict[str, Any]]


@dataclass(frozen=True)
class Job:
    """One trajectory solve: a trajectory, a solver name, its options and a seed."""

    trajectory: Trajectory
    solver: str
    options: Mapping[str, Any]
    seed: int


#: Solvers built in a worker process, by mechanism and job settings.
_WORKER_SOLVERS: dict[tuple[Any, ...], LimbSolvers] = {}
#: Where a worker process reports each solved point (set by :func:`_init_worker`).
_WORKER_PROGRESS: Any = None


def _init_worker(progress_queue: Any) -> None:
    """Worker start-up: Ctrl-C is the main process's to handle; SIGTERM ends the worker."""
    global _WORKER_PROGRESS
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    _WORKER_PROGRESS = progress_queue


def _solve_job(built: LimbSolvers, job: Job, progress: Callable[[int], None] | None) -> Solved:
    """Solve one job (a failure names the job's solver and seed)."""
    result = solve_trajectory(built, job.trajectory, seed=job.seed, progress=progress)
    return result, built.options()


def _worker_solve(mechanism: Mechanism, job: Job) -> Solved:
    """Solve one job in a worker process, building its solvers once per process.

    The mechanism arrives pickled as data; its CasADi functions are rebuilt here.
    """
    key = (mechanism.name, job.solver, tuple(sorted(job.options.items())))
    if key not in _WORKER_SOLVERS:
        _WORKER_SOLVERS[key] = make_limb_solvers(job.solver, mechanism, **job.options)
    queue = _WORKER_PROGRESS
    return _solve_job(_WORKER_SOLVERS[key], job, None if queue is None else queue.put)


def _solve_here(mechanism: Mechanism, jobs: Sequence[Job],
                progress: Callable[[int], None] | None,
                prebuilt: Mapping[str, LimbSolvers] | None) -> list[Solved]:
    """Solve every job in this process, in order, building each solver once."""
    built: dict[str, LimbSolvers] = dict(prebuilt or {})
    out = []
    for job in jobs:
        if job.solver not in built:
            built[job.solver] = make_limb_solvers(job.solver, mechanism, **job.options)
        out.append(_solve_job(built[job.solver], job, progress))
    return out


def solve_jobs(
    mechanism: Mechanism,
    jobs: Sequence[Job],
    workers: int,
    progress: Callable[[int], None] | None,
    prebuilt: Mapping[str, LimbSolvers] | None = None,
) -> list[Solved]:
    """Solve every job, in this process or spread over ``workers`` processes.

    Either way the first failing job in job order is the one reported, so the
    error does not depend on the number of workers or on which finishes first.
    ``prebuilt`` solvers are used in this process instead of building new ones.
    One pool serves every job, the stochastic (long) ones submitted first so
    that the short ones fill the gaps at the end.
    """
    if workers <= 1 or len(jobs) == 1:
        return _solve_here(mechanism, jobs, progress, prebuilt)
    methods = multiprocessing.get_all_start_methods()
    context = multiprocessing.get_context("fork" if "fork" in methods else "spawn")
    queue = context.SimpleQueue()  # put writes at once: reported before the job's result
    pool = context.Pool(min(workers, len(jobs)), _init_worker, (queue,))
    try:
        longest_first = sorted(range(len(jobs)),
                               key=lambda k: not is_stochastic(jobs[k].solver))
        submitted = {k: pool.apply_async(_worker_solve, (mechanism, jobs[k]))
                     for k in longest_first}
        pending = [submitted[k] for k in range(len(jobs))]  # job order, for the errors
        while not all(p.ready() for p in pending):
            running = next((p for p in pending if not p.ready()), None)
            if running is not None:  # the last one may have finished since the loop's test
                running.wait(0.05)
            _drain(queue, progress)
            _raise_first_failure(pending)
        _drain(queue, progress)
        results = [p.get() for p in pending]
        pool.close()
    finally:
        pool.terminate()  # at once: Ctrl-C must not wait for running solves
        pool.join()
    return results


def _drain(queue: Any, progress: Callable[[int], None] | None) -> None:
    """Report every point the workers have finished so far.

    The queue is a ``SimpleQueue``, whose ``put`` writes to the pipe before it
    returns, so a job's points are all here once its result is ready (a
    ``Queue``'s feeder thread may still hold them).
    """
    while not queue.empty():
        index = queue.get()
        if progress is not None:
            progress(index)


def _raise_first_failure(pending: Sequence[Any]) -> None:
    """Raise the error of the first job in order, once every job before it has succeeded."""
    for p in pending:
        if not p.ready():
            return
        if not p.successful():
            p.get()  # re-raises the worker's exception
