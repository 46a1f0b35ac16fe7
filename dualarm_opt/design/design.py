"""Design by optimisation: the parameters and the joint paths of a mechanism in one NLP.

:func:`design` minimises a criterion over a mechanism's numeric parameters
(:func:`~dualarm_opt.mechanism.parameters.mechanism_parameters`) and every
limb's joint paths at once (:mod:`~dualarm_opt.design.problem`). The NLP is
local, so it is solved from several starts: the first at the mechanism's own
design (its defaults, clipped into the bounds, or the given ``start``), the
others drawn uniformly in the bounds from ``seed``. Each start's joint paths
come from the ``exact`` tracker at its design; the NLP is solved with the
parameters fixed there first and then freed from that solution
(:func:`~dualarm_opt.design.tasks.solve_point`). The best feasible result
wins; every start's outcome is reported.

The NLP's joint paths are free within the closure, so a redundant limb's
self-motion is optimised too: its optimum is at most what the standard
pipeline reaches at the same design. The result therefore also carries the
design re-evaluated through that pipeline (the ``exact`` tracker and the
selection's criterion) and the same NLP with the parameters fixed at the
mechanism's own design.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.checks import is_real
from dualarm_opt.design.objectives import DESIGN_OBJECTIVES
from dualarm_opt.design.parametric import DesignParameterError, ParametricMechanism
from dualarm_opt.design.problem import DesignProblem
from dualarm_opt.design.setup import DesignSetup
from dualarm_opt.design.solution import Check
from dualarm_opt.design.spec import MAX_STARTS
from dualarm_opt.design.tasks import PointOutcome, solve_point, solve_points, tracked_paths
from dualarm_opt.exceptions import (
    DesignInfeasibleError,
    DualArmOptError,
    IKFailedError,
    UnknownNameError,
)
from dualarm_opt.mechanism import get_study_defaults
from dualarm_opt.physics.statics import Payload, scheme_statics
from dualarm_opt.schemes.screws import DEFAULT_RTOL
from dualarm_opt.selection import select_schemes
from dualarm_opt.trajectory import Trajectory


class SchemeNotValidError(DesignParameterError):
    """The scheme's singularity margin is not above the rank tolerance at a start design."""


@dataclass(frozen=True)
class StartOutcome:
    """One start of a design.

    Attributes
    ----------
    start
        The start's parameters by name.
    parameters
        Where the NLP ended, by name (the start when unreachable).
    objective
        The criterion there (NaN unless feasible).
    status
        IPOPT's status, or ``unreachable: ...`` when the limbs cannot follow
        the trajectory at the start's design.
    feasible
        Whether the result closes the chain within the limits and margin bound.
    closure_mm
        Its largest gap between a limb's tip and its planned pose (NaN when unreachable).
    iterations
        IPOPT iterations.
    time_s
        Tracking and solve time [s].
    """

    start: dict[str, float]
    parameters: dict[str, float]
    objective: float
    status: str
    feasible: bool
    closure_mm: float
    iterations: int
    time_s: float


@dataclass(frozen=True)
class DesignResult:
    """The optimal design of :func:`design`.

    Attributes
    ----------
    parameters
        The optimal parameters by name, in the mechanism's units (mm).
    objective
        The criterion at the optimum (NLP paths), in ``unit``.
    objective_default
        The same NLP with the parameters fixed at the mechanism's own design
        (NaN when its limbs cannot follow the trajectories there).
    reevaluated
        The criterion of the optimal design through the standard pipeline
        (``exact`` tracker, selection), NaN when the tracker fails there.
    objective_name, unit
        The criterion and its unit.
    status
        IPOPT's status of the winning start.
    iterations
        Its IPOPT iterations.
    time_s
        Wall-clock time of the whole design [s].
    starts
        Every start's outcome, in order.
    paths
        Per trajectory, the optimal joint paths (n_points, n_joints) [rad] or [mm].
    check
        The independent check of the optimum.
    """

    parameters: dict[str, float]
    objective: float
    objective_default: float
    reevaluated: float
    objective_name: str
    unit: str
    status: str
    iterations: int
    time_s: float
    starts: tuple[StartOutcome, ...]
    paths: tuple[FloatArray, ...]
    check: Check


def design(
    mechanism: str | Path,
    trajectories: Sequence[Trajectory],
    scheme: Sequence[int],
    objective: str = "q_paper",
    parameters: Mapping[str, tuple[float, float]] | None = None,
    *,
    starts: int = 8,
    seed: int = 0,
    start: Mapping[str, float] | None = None,
    min_margin: float | None = None,
    limit_margin: float = 0.0,
    payload: Payload | None = None,
    client: Any = None,
    progress: Callable[[int], None] | None = None,
) -> DesignResult:
    """Minimise ``objective`` over the design parameters and the joint paths.

    Parameters
    ----------
    mechanism
        A built-in mechanism's name or a mechanism file.
    trajectories
        The planned platform trajectories (the objective is summed over them).
    scheme
        The actuated joints, 1-based across the mechanism.
    objective
        A name in :data:`~dualarm_opt.design.objectives.DESIGN_OBJECTIVES`.
    parameters
        Per design parameter, its ``(lower, upper)`` bounds (mm for ``*_mm``).
    starts
        Number of starts, from 1 to :data:`~dualarm_opt.design.spec.MAX_STARTS`.
    seed
        Seed of the starts after the first (the caller's random state is untouched).
    start
        The first start's values of some parameters (default: the
        mechanism's own, clipped into the bounds).
    min_margin
        Least singularity margin along the paths (default none).
    limit_margin
        Distance kept from every joint limit [rad] or [mm].
    payload
        What the platform carries (the load objectives).
    client
        A ``distributed.Client`` to run the starts on (default: this process).
    progress
        Called with the number of starts finished.

    Raises
    ------
    ~dualarm_opt.design.parametric.DesignParameterError
        Unknown parameter, bad bounds, starts < 1, a bad seed, a start outside
        the bounds, a load objective without a payload, or a scheme not valid
        at the first start.
    ~dualarm_opt.exceptions.UnknownNameError
        An unknown objective.
    ~dualarm_opt.exceptions.DesignInfeasibleError
        When no start gives a solution that closes the chain.
    """
    begin = time.perf_counter()
    for name, value, least in (("starts", starts, 1), ("seed", seed, 0)):
        if not (isinstance(value, int) and not isinstance(value, bool) and value >= least):
            raise DesignParameterError(f"{name} must be an integer >= {least}, got {value!r}")
    if starts > MAX_STARTS:
        raise DesignParameterError(f"starts must be at most {MAX_STARTS}, got {starts}")
    setup = design_setup(mechanism, trajectories, scheme, objective, parameters,
                         min_margin=min_margin, limit_margin=limit_margin, payload=payload)
    problem = DesignProblem(setup)
    points = start_points(problem.parametric, starts, seed, start)
    check_scheme_valid(problem, points[0])
    outcomes = solve_points(problem, points, fixed=False, client=client, progress=progress)
    reported = tuple(_reported(problem, o) for o in outcomes)
    best = _best(outcomes)
    if best is None or best.solution is None or best.check is None:
        raise DesignInfeasibleError(_infeasible_message(reported), reported)
    solution = best.solution
    default = solve_point(problem, problem.parametric.defaults, fixed=True)
    return DesignResult(
        problem.parametric.values(solution.parameters), solution.objective, default.objective,
        reevaluate(problem, solution.parameters), setup.objective,
        DESIGN_OBJECTIVES[setup.objective].unit, solution.status, solution.iterations,
        time.perf_counter() - begin, reported, solution.paths, best.check)


@dataclass(frozen=True)
class CandidateDesign:
    """One candidate scheme's design in :func:`design_candidates`.

    Attributes
    ----------
    scheme
        The actuated joints, 1-based.
    result
        Its optimal design, or None when no start closed the chain.
    error
        Why it is infeasible (empty when ``result`` is set).
    """

    scheme: tuple[int, ...]
    result: DesignResult | None
    error: str = ""


def design_candidates(mechanism: str | Path, trajectories: Sequence[Trajectory],
                      objective: str, parameters: Mapping[str, tuple[float, float]],
                      **options: Any) -> tuple[CandidateDesign, ...]:
    """:func:`design` for every candidate scheme, ranked by the optimal criterion.

    The candidates are those of the selection
    (:func:`~dualarm_opt.selection.candidates.default_candidates`, with the
    mechanism's study defaults) at the first start's design; a candidate that
    is not valid there is left out, one whose design is infeasible is ranked
    last with its reason. ``options`` are :func:`design`'s keyword arguments.
    """
    from dualarm_opt.selection import default_candidates

    shape = ParametricMechanism(mechanism, dict(parameters))
    first = start_points(shape, 1, 0, options.get("start"))[0]
    out = []
    for candidate in default_candidates(shape.build(first), get_study_defaults(mechanism)):
        try:
            result = design(mechanism, trajectories, candidate.joints, objective, parameters,
                            **options)
            out.append(CandidateDesign(candidate.joints, result))
        except DesignInfeasibleError as exc:
            out.append(CandidateDesign(candidate.joints, None, str(exc)))
        except SchemeNotValidError:  # not valid at the first start's design: left out
            pass
    if not out:
        raise DesignParameterError("no candidate scheme is valid at the first start's design")
    return tuple(sorted(out, key=lambda c: c.result.objective if c.result else math.inf))


def design_setup(mechanism: str | Path, trajectories: Sequence[Trajectory],
                 scheme: Sequence[int], objective: str,
                 parameters: Mapping[str, tuple[float, float]] | None, *,
                 min_margin: float | None = None, limit_margin: float = 0.0,
                 payload: Payload | None = None) -> DesignSetup:
    """The checked :class:`~dualarm_opt.design.setup.DesignSetup` of the arguments."""
    if not isinstance(objective, str) or objective not in DESIGN_OBJECTIVES:
        raise UnknownNameError("design objective", str(objective), list(DESIGN_OBJECTIVES))
    if DESIGN_OBJECTIVES[objective].needs_payload and (payload is None or payload.is_zero):
        raise DesignParameterError(f"objective {objective} needs a payload")
    if not parameters or not isinstance(parameters, Mapping):
        raise DesignParameterError("a design needs at least one parameter with its bounds, "
                                   "{name: (lower, upper)}")
    for name, pair in parameters.items():
        if not (isinstance(pair, tuple | list) and len(pair) == 2
                and all(is_real(v) for v in pair)):
            raise DesignParameterError(f"design parameter {name}: bounds must be two numbers "
                                       f"(lower, upper), got {pair!r}")
    if not all(isinstance(j, int | np.integer) and not isinstance(j, bool) for j in scheme):
        raise DesignParameterError(f"scheme must hold 1-based joint numbers, got {list(scheme)}")
    if min_margin is not None and not (is_real(min_margin) and 0 < min_margin < 1):
        raise DesignParameterError(f"min_margin must be a number in (0, 1), got {min_margin!r}")
    if not (is_real(limit_margin) and 0 <= limit_margin < math.inf):
        raise DesignParameterError(f"limit_margin must be a finite number >= 0 [rad or mm], "
                                   f"got {limit_margin!r}")
    if not trajectories or not all(isinstance(t, Trajectory) for t in trajectories):
        raise DesignParameterError("a design needs one or more Trajectory objects")
    names = [t.name for t in trajectories]
    if len(set(names)) != len(names):
        raise DesignParameterError(f"two trajectories are named "
                                   f"{next(n for n in names if names.count(n) > 1)!r}")
    return DesignSetup(mechanism, tuple((n, (float(lo), float(hi)))
                                        for n, (lo, hi) in parameters.items()),
                       tuple(trajectories), tuple(int(j) for j in scheme), objective,
                       None if min_margin is None else float(min_margin), float(limit_margin),
                       payload if payload is not None else Payload())


def start_points(shape: ParametricMechanism, n: int, seed: int,
                 start: Mapping[str, float] | None = None) -> list[FloatArray]:
    """The starts of a design.

    The mechanism's own design clipped into the bounds (or ``start``), then
    ``n - 1`` points drawn uniformly in the bounds from ``seed``.
    """
    first = np.clip(shape.defaults, shape.lower, shape.upper)
    for name, value in (start or {}).items():
        if name not in shape.names:
            raise DesignParameterError(f"start names {name!r}, not a design parameter "
                                       f"({', '.join(shape.names)})")
        i = shape.names.index(name)
        if not (is_real(value) and shape.lower[i] <= value <= shape.upper[i]):
            raise DesignParameterError(f"start {name} = {value!r} is outside its bounds "
                                       f"[{shape.lower[i]:g}, {shape.upper[i]:g}]")
        first[i] = float(value)
    rng = np.random.default_rng(seed)
    return [first, *rng.uniform(shape.lower, shape.upper, size=(n - 1, shape.n_parameters))]


def check_scheme_valid(problem: DesignProblem, parameters: FloatArray) -> None:
    """Raise unless the scheme is valid (margin above the rank tolerance) at a start design.

    The margin is taken along the tracked paths there; when the limbs cannot
    follow the trajectories at that design, at its home configuration.
    """
    mechanism = problem.parametric.build(parameters)
    try:
        paths = tracked_paths(problem, parameters)
        poses = [(q, t.centres_mm, t.rotations) for q, t in
                 zip(paths, problem.setup.trajectories, strict=True)]
    except IKFailedError:
        q = mechanism.home_configuration[None, :]
        centres, rotations = mechanism.platform_poses(q)
        poses = [(q, centres[:, 0], rotations[:, 0])]  # the pose the first limb implies
    margin = min(scheme_statics(mechanism, [problem.scheme], q, c, r, Payload())[0]
                 .min_singularity_margin for q, c, r in poses)
    if not margin > DEFAULT_RTOL:
        shown = " ".join(str(j) for j in problem.scheme.joints)
        raise SchemeNotValidError(
            f"scheme {shown} is not valid at the start design "
            f"({_shown(problem, parameters)}): its singularity margin {margin:.2e} is not above "
            f"the rank tolerance {DEFAULT_RTOL:g}")


def reevaluate(problem: DesignProblem, parameters: FloatArray) -> float:
    """The criterion of the design at ``parameters`` through the standard pipeline.

    The ``exact`` tracker and the selection's criterion of the same name,
    summed over the trajectories; NaN when the tracker fails at this design.
    """
    setup = problem.setup
    payload = setup.payload if not setup.payload.is_zero else None
    try:
        results = select_schemes(problem.parametric.build(parameters), setup.trajectories,
                                 solvers=("exact",), candidates=[problem.scheme],
                                 criteria=(setup.objective,), payload=payload,
                                 difference=setup.difference)
    except DualArmOptError:  # the tracker fails there, or the selection refuses the paths
        return math.nan
    return float(sum(r.selections["exact"].criteria.values[0, 0]  # type: ignore[union-attr]
                     for r in results.values()))


def _best(outcomes: Sequence[PointOutcome]) -> PointOutcome | None:
    feasible = [o for o in outcomes if o.feasible and math.isfinite(o.objective)]
    return min(feasible, key=lambda o: o.objective) if feasible else None


def _reported(problem: DesignProblem, outcome: PointOutcome) -> StartOutcome:
    shape, solution = problem.parametric, outcome.solution
    end = solution.parameters if solution is not None else outcome.start
    closure = outcome.check.closure_mm if outcome.check is not None else math.nan
    return StartOutcome(shape.values(outcome.start), shape.values(end), outcome.objective,
                        outcome.status, outcome.feasible, closure,
                        solution.iterations if solution is not None else 0, outcome.time_s)


def _shown(problem: DesignProblem, parameters: FloatArray) -> str:
    return ", ".join(f"{n} = {v:g}" for n, v in problem.parametric.values(parameters).items())


def _infeasible_message(starts: Sequence[StartOutcome]) -> str:
    unreachable = sum(s.status.startswith("unreachable") for s in starts)
    return (f"the design is infeasible: none of {len(starts)} starts closes the chain within the "
            f"bounds ({unreachable} unreachable at their start design, "
            f"{len(starts) - unreachable} ended without closing the chain)")
