"""One sweep task, run on a Dask worker: enumeration, IK and selection, as table rows.

A worker keeps the mechanisms and solvers it has built (:data:`_CACHE`,
keyed by the task's mechanism recipe and solver settings, least recently
used dropped beyond :data:`CACHE_SIZE` mechanisms), so tasks of one design
on one worker build their CasADi functions and solvers once.
"""

from __future__ import annotations

import time
from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from dualarm_opt.criteria import CRITERIA, CriteriaResult
from dualarm_opt.mechanism import Mechanism
from dualarm_opt.screws import InputScheme
from dualarm_opt.selection import select_scheme
from dualarm_opt.solvers import LimbSolvers, make_limb_solvers
from dualarm_opt.sweep.spec import MechanismRecipe, Task

#: Mechanisms a worker keeps built, with their solvers.
CACHE_SIZE = 8


@dataclass
class _Built:
    mechanism: Mechanism
    solvers: dict[tuple[Any, ...], LimbSolvers]


_CACHE: OrderedDict[MechanismRecipe, _Built] = OrderedDict()


def _built(task: Task) -> tuple[Mechanism, LimbSolvers]:
    """The task's mechanism and solvers, from this worker's cache or built now."""
    entry = _CACHE.pop(task.mechanism, None)
    if entry is None:
        entry = _Built(task.mechanism.build(), {})
    _CACHE[task.mechanism] = entry  # most recently used last
    while len(_CACHE) > CACHE_SIZE:
        _CACHE.popitem(last=False)
    key = (task.solver, task.solver_options)
    if key not in entry.solvers:
        entry.solvers[key] = make_limb_solvers(task.solver, entry.mechanism,
                                               **dict(task.solver_options))
    return entry.mechanism, entry.solvers[key]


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
            mechanism, task.trajectory, (task.solver,), seeds=(task.seed,),
            difference=task.difference, tie_rtol=task.tie_rtol,
            solver_options={task.solver: dict(task.solver_options)}, criteria=task.criteria,
            payload=task.payload, weights=None if task.weights is None else dict(task.weights),
            limb_solvers={task.solver: solvers})
        criteria = result.selections[task.solver].criteria
        if criteria is None:  # select_scheme always evaluates the criteria
            raise RuntimeError("the selection returned no criteria")
        rows = candidate_rows(criteria)
    except Exception as exc:
        return TaskResult(task, "failed", f"{type(exc).__name__}: {exc}",
                          time.perf_counter() - start)
    return TaskResult(task, "ok", "", time.perf_counter() - start, tuple(rows))


def joints_text(scheme: InputScheme) -> str:
    """``"2 3 4 7 8 9 10 13"``: a scheme's 1-based joints separated by spaces."""
    return " ".join(map(str, scheme.joints))


def candidate_rows(criteria: CriteriaResult) -> list[dict[str, Any]]:
    """Per candidate: joints, labels, score, each criterion's value and rank, Pareto set, choice."""
    ranks = {name: {s.scheme: s.rank for s in scores}
             for name, scores in criteria.rankings.items()}
    rows = []
    for scheme, values in zip(criteria.candidates, criteria.values, strict=True):
        row: dict[str, Any] = {"joints": joints_text(scheme), "labels": scheme.label,
                               "score": scheme.score}
        for name, value in zip(criteria.criteria, values, strict=True):
            row[name] = float(value)
            row[f"rank_{name}"] = ranks[name][scheme]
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
