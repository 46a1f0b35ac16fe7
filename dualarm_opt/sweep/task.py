"""One sweep task, run on a Dask worker: enumeration, IK and selection, as table rows.

A worker keeps what it builds for the tasks it runs: the last
:data:`CACHE_SIZE` mechanisms (by recipe), with their CasADi functions, and
one :class:`~dualarm_opt.solvers.registry.SolverCache`, which shares the IK solvers of
equal limb chains across designs (a sweep over base spacing or grasp width
builds them once per worker).
"""

from __future__ import annotations

import time
from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from dualarm_opt.home import at_found_home
from dualarm_opt.mechanism import Mechanism, get_study_defaults
from dualarm_opt.selection import CRITERIA, CriteriaResult, select_scheme
from dualarm_opt.solvers import LimbSolvers, SolverCache
from dualarm_opt.sweep.spec import MechanismRecipe, Task

#: Mechanisms a worker keeps built.
CACHE_SIZE = 8

_MECHANISMS: OrderedDict[MechanismRecipe, Mechanism] = OrderedDict()
_SOLVERS = SolverCache()


def _built(task: Task) -> tuple[Mechanism, LimbSolvers]:
    """The task's mechanism and solvers, from this worker's caches or built now."""
    mechanism = _MECHANISMS.pop(task.mechanism, None) or at_found_home(task.mechanism.build())
    _MECHANISMS[task.mechanism] = mechanism  # most recently used last
    while len(_MECHANISMS) > CACHE_SIZE:
        _MECHANISMS.popitem(last=False)
    return mechanism, _SOLVERS.limb_solvers(task.solver, mechanism, **dict(task.solver_options))


@dataclass(frozen=True)
class TaskResult:
    """What a task returns.

    Attributes
    ----------
    task
        The task.
    status
        ``"ok"`` or ``"failed"``.
    error
        The failure in one line ('' when ok).
    time_s
        Wall-clock time of the task on its worker [s].
    rows
        One row per candidate (see :func:`candidate_rows`); empty when failed.
    persistent
        False for a failure of the cluster rather than of the task (a worker
        lost too often): such a result is not stored, so ``--resume`` runs
        the task again.
    """

    task: Task
    status: str
    error: str
    time_s: float
    rows: tuple[dict[str, Any], ...] = ()
    persistent: bool = True


def run_task(task: Task) -> TaskResult:
    """Run one task; any error is recorded in the result, never raised."""
    start = time.perf_counter()
    try:
        mechanism, solvers = _built(task)
        result = select_scheme(
            mechanism, task.trajectory, study_defaults=get_study_defaults(task.mechanism.spec),
            solvers=(task.solver,), seeds=(task.seed,),
            difference=task.difference, tie_rtol=task.tie_rtol,
            solver_options={task.solver: dict(task.solver_options)}, criteria=task.criteria,
            payload=task.payload, weights=None if task.weights is None else dict(task.weights),
            limb_solvers={task.solver: solvers}, motors=task.motors)
        criteria = result.selections[task.solver].criteria
        if criteria is None:  # select_scheme always evaluates the criteria
            raise RuntimeError("the selection returned no criteria")
        rows = candidate_rows(criteria)
    except Exception as exc:
        return TaskResult(task, "failed", f"{type(exc).__name__}: {exc}",
                          time.perf_counter() - start)
    return TaskResult(task, "ok", "", time.perf_counter() - start, tuple(rows))


def run_tasks(tasks: Sequence[Task]) -> list[TaskResult]:
    """Run several tasks one after the other on one worker (one Dask task for all of them)."""
    return [run_task(task) for task in tasks]


def candidate_rows(criteria: CriteriaResult) -> list[dict[str, Any]]:
    """Per candidate: joints, labels, score, each criterion's value and rank, Pareto set, choice."""
    rows = []
    for scheme, values in zip(criteria.candidates, criteria.values, strict=True):
        row: dict[str, Any] = {"joints": scheme.joints_text, "labels": scheme.label,
                               "score": scheme.score}
        for name, value in zip(criteria.criteria, values, strict=True):
            row[name] = float(value)
            row[f"rank_{name}"] = criteria.rank_of(scheme, name)
        row["pareto"] = scheme in criteria.pareto
        row["recommended"] = scheme == criteria.recommended
        rows.append(row)
    return rows


def best_by_criterion(rows: Sequence[dict[str, Any]], criterion: str) -> tuple[str, float]:
    """The rank-1 schemes' joints joined by ``|`` (ties, in candidate order), and the best value.

    The best value is the extreme of the tied values (the smallest, or the
    largest for a maximised criterion): ties agree to the tie tolerance only.
    """
    best = [r for r in rows if r[f"rank_{criterion}"] == 1]
    values = [float(r[criterion]) for r in best]
    return "|".join(r["joints"] for r in best), max(values) if CRITERIA[criterion] else min(values)
