"""One design solve from a start point, and many of them in this process or on Dask.

A start (a multi-start's point, or a grid point with the parameters fixed) is
initialised the way the rest of the library solves a mechanism: the numeric
mechanism is built at the start's parameters and every trajectory is tracked
with the ``exact`` tracker; those joint paths start the NLP, first with the
parameters fixed, then (a design's start) free. A start whose
trajectory the limbs cannot reach there is reported as unreachable, with the
tracker's message. Every result is checked independently
(:meth:`~dualarm_opt.design.problem.DesignProblem.check`).

On Dask each worker builds the NLP of a setup once and keeps it for the
setup's later tasks; the tasks are chunks of points, so a task's overhead is
paid a few times per worker rather than once per point.
"""

from __future__ import annotations

import hashlib
import math
import pickle
import time
import uuid
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.design.problem import DesignProblem
from dualarm_opt.design.setup import DesignSetup
from dualarm_opt.design.solution import Check, Solution
from dualarm_opt.exceptions import IKFailedError
from dualarm_opt.solvers import make_limb_solvers, solve_trajectory

#: Status of a start whose trajectory the limbs cannot reach.
UNREACHABLE = "unreachable"


@dataclass(frozen=True)
class PointOutcome:
    """One start solved.

    Attributes
    ----------
    start
        The start's parameters, in the setup's order.
    solution
        The NLP's solution, or None when the start is unreachable.
    check
        Its independent check, or None.
    status
        IPOPT's return status, or ``unreachable: ...`` with the tracker's message.
    time_s
        Wall-clock time of the start: tracking and solve [s].
    """

    start: FloatArray
    solution: Solution | None
    check: Check | None
    status: str
    time_s: float

    @property
    def feasible(self) -> bool:
        """Whether the solution closes the chain within the limits and margin bound."""
        return self.check is not None and self.check.feasible

    @property
    def objective(self) -> float:
        """The criterion at the solution, NaN unless it is feasible."""
        return self.solution.objective if self.feasible and self.solution else math.nan


def tracked_paths(problem: DesignProblem, parameters: FloatArray) -> list[FloatArray]:
    """Every trajectory's joint paths (n_points, n_joints) tracked at ``parameters``.

    Raises :class:`~dualarm_opt.exceptions.IKFailedError` when a limb cannot
    follow a trajectory there.
    """
    solvers = make_limb_solvers("exact", problem.parametric.build(parameters))
    return [solve_trajectory(solvers, t).q for t in problem.setup.trajectories]


def solve_point(problem: DesignProblem, start: FloatArray, *, fixed: bool) -> PointOutcome:
    """Track the trajectories at ``start`` and solve the NLP from there.

    The NLP is first solved with the parameters fixed at ``start`` (a grid
    point's inner problem). Unless ``fixed``, the parameters are then freed
    and the NLP solved again from that solution (from the tracked paths
    where it does not close the chain); the freed solution is kept only where
    it is feasible and no worse, so a start's result is never worse than the
    grid's inner problem at its point. Freeing the parameters from the
    tracked paths directly lets IPOPT move them while the paths are still far
    from optimal, and it stalls in worse minima of the self-motion (on the
    paper robot 3.8e-14 against 9.3e-15 rad^2/s^4).
    """
    begin = time.perf_counter()
    start = np.asarray(start, dtype=float)
    try:
        paths = tracked_paths(problem, start)
    except IKFailedError as exc:
        return PointOutcome(start, None, None, f"{UNREACHABLE}: {exc}",
                            time.perf_counter() - begin)
    solution = problem.solve(start, paths, fixed=True)
    check = problem.check(solution)
    if not fixed:
        solution, check = _freed(problem, solution, check, paths)
    return PointOutcome(start, solution, check, solution.status, time.perf_counter() - begin)


def _freed(problem: DesignProblem, inner: Solution, check: Check,
           paths: Sequence[FloatArray]) -> tuple[Solution, Check]:
    """The NLP with free parameters from the fixed-parameter solution ``inner``."""
    start = inner.paths if check.feasible else paths
    free = problem.solve(inner.parameters, start, fixed=False)
    free_check = problem.check(free)
    iterations, time_s = inner.iterations + free.iterations, inner.time_s + free.time_s
    if free_check.feasible and not (check.feasible and free.objective > inner.objective):
        return replace(free, iterations=iterations, time_s=time_s,
                       status=f"fixed: {inner.status}; free: {free.status}"), free_check
    return replace(inner, iterations=iterations, time_s=time_s,
                   status=f"fixed: {inner.status}; free: {free.status}, not kept "
                          "(not closing the chain or worse)"), check


_PROBLEMS: dict[str, DesignProblem] = {}


def _key(setup: DesignSetup) -> str:
    return hashlib.sha256(pickle.dumps(setup)).hexdigest()


def _solve_chunk(setup: DesignSetup, key: str, starts: FloatArray,
                 fixed: bool) -> list[PointOutcome]:
    """A Dask task: several points of one setup, its NLP built once per worker."""
    if key not in _PROBLEMS:
        _PROBLEMS.clear()  # one setup at a time: a worker does not hoard NLPs
        _PROBLEMS[key] = DesignProblem(setup)
    return [solve_point(_PROBLEMS[key], s, fixed=fixed) for s in starts]


def solve_points(problem: DesignProblem, starts: Sequence[FloatArray], *, fixed: bool,
                 client: Any = None, progress: Callable[[int], None] | None = None,
                 ) -> list[PointOutcome]:
    """Solve from every start, in this process or, given a Dask ``client``, on its cluster.

    ``progress`` is called once per point finished, with the number finished so far.
    Outcomes are in the order of ``starts``.
    """
    points = np.asarray(starts, dtype=float).reshape(len(starts), -1)
    if client is None:
        out = []
        for point in points:
            out.append(solve_point(problem, point, fixed=fixed))
            if progress is not None:
                progress(len(out))
        return out
    return _on_dask(client, problem.setup, points, fixed, progress)


def _on_dask(client: Any, setup: DesignSetup, points: FloatArray, fixed: bool,
             progress: Callable[[int], None] | None) -> list[PointOutcome]:
    from distributed import as_completed

    from dualarm_opt.cluster import chunk_ranges

    chunks = [np.asarray(part) for part in chunk_ranges(len(points), client)]
    key, token = _key(setup), uuid.uuid4().hex[:8]
    shared = client.scatter(setup, broadcast=True)
    futures = {client.submit(_solve_chunk, shared, key, points[c], fixed, pure=False,
                             key=f"dualarm-opt-design-{token}-{n}"): c
               for n, c in enumerate(chunks)}
    out: list[PointOutcome | None] = [None] * len(points)
    done = 0
    try:
        for future in as_completed(futures):
            for index, outcome in zip(futures[future], future.result(), strict=True):
                out[index] = outcome
            future.release()
            for _ in futures[future]:
                done += 1
                if progress is not None:
                    progress(done)
    finally:
        client.cancel([f for f in futures if not f.done()])
    return [o for o in out if o is not None]
