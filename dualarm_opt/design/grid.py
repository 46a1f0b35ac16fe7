"""The grid baseline of a design: the same NLP with the parameters fixed on a grid.

Each grid point is the inner problem of a design: the parameters fixed, the
joint paths free within the closure (started from the ``exact`` tracker at
that design). The best grid point is what a brute-force sweep of the design
finds; :func:`~dualarm_opt.design.design` should do at least as well.

A grid has at most :data:`MAX_GRID_POINTS` points (50 per axis for two
parameters, 7 per axis for four): one point of the paper's robot on ``z0``
takes 2 to 7 s (tracking and NLP, one process on a 2-core machine; the
benchmark's 7^4 grid took 4,019 s on two), so the largest grid takes one to
five hours. A larger grid is refused before any point is built.
"""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.design.parametric import DesignParameterError
from dualarm_opt.design.problem import DesignProblem
from dualarm_opt.design.tasks import solve_points

#: Most points of a grid (about 7 s each, module docstring): 20 x 20.
MAX_GRID_POINTS = 2_500


@dataclass(frozen=True)
class GridResult:
    """The fixed-parameter NLP on a grid of designs.

    Attributes
    ----------
    names
        The gridded parameters, in order.
    all_names
        Every design parameter, in the order of ``points``' columns.
    axes
        Each gridded parameter's values, in its unit.
    points
        Every grid point's full parameter vector (the setup's order), (n, n_p).
    objective
        The criterion at each point (NaN where infeasible or unreachable), (n,).
    status
        Each point's IPOPT status, or ``unreachable: ...``.
    time_s
        Wall-clock time of the whole grid [s].
    """

    names: tuple[str, ...]
    all_names: tuple[str, ...]
    axes: tuple[FloatArray, ...]
    points: FloatArray
    objective: FloatArray
    status: tuple[str, ...]
    time_s: float

    def values(self, index: int) -> dict[str, float]:
        """The gridded parameters of point ``index`` by name."""
        row = self.points[index]
        return {n: float(row[self.all_names.index(n)]) for n in self.names}

    @property
    def best(self) -> int:
        """Index of the best feasible point (raises when there is none)."""
        if not np.any(np.isfinite(self.objective)):
            raise DesignParameterError("no grid point is feasible")
        return int(np.nanargmin(self.objective))


def check_grid_size(per_axis: int, n_parameters: int) -> int:
    """The number of points of a grid of ``per_axis`` values on ``n_parameters`` axes.

    Raises
    ------
    ~dualarm_opt.design.parametric.DesignParameterError
        When ``per_axis`` is not an integer >= 2, or the grid has more than
        :data:`MAX_GRID_POINTS` points.
    """
    if not (isinstance(per_axis, int) and not isinstance(per_axis, bool) and per_axis >= 2):
        raise DesignParameterError(f"a grid needs at least 2 points per axis, got {per_axis!r}")
    count: int = per_axis ** n_parameters
    if count > MAX_GRID_POINTS:
        shown = f"{count:,}" if count < 10**15 else "more than 10^15"
        raise DesignParameterError(
            f"a grid of {per_axis:,} points per axis on {n_parameters} parameters has {shown} "
            f"points; at most {MAX_GRID_POINTS:,} are solved (2 to 7 s each: "
            f"{math.isqrt(MAX_GRID_POINTS)} per axis for two parameters)")
    return count


def grid_points(problem: DesignProblem, per_axis: int, names: Sequence[str] | None = None,
                others: Mapping[str, float] | None = None) -> tuple[tuple[FloatArray, ...],
                                                                    FloatArray]:
    """The axes and the points of a grid: ``per_axis`` values per gridded parameter.

    The gridded parameters span their bounds (the end points included); the
    others stay at ``others`` (default: the mechanism's own values clipped
    into their bounds).

    Raises
    ------
    ~dualarm_opt.design.parametric.DesignParameterError
        Fewer than 2 points per axis, more than :data:`MAX_GRID_POINTS` in
        all, or an unknown parameter.
    """
    shape = problem.parametric
    chosen = tuple(names) if names is not None else shape.names
    check_grid_size(per_axis, len(chosen))
    unknown = [n for n in chosen if n not in shape.names]
    if unknown:
        raise DesignParameterError(f"grid parameter {unknown[0]!r} is not a design parameter "
                                   f"({', '.join(shape.names)})")
    base = np.clip(shape.defaults, shape.lower, shape.upper)
    for name, value in (others or {}).items():
        base[shape.names.index(name)] = value
    index = [shape.names.index(n) for n in chosen]
    axes = tuple(np.linspace(shape.lower[i], shape.upper[i], per_axis) for i in index)
    points = np.tile(base, (per_axis ** len(chosen), 1))
    for row, values in enumerate(itertools.product(*axes)):
        points[row, index] = values
    return axes, points


def design_grid(problem: DesignProblem, per_axis: int, names: Sequence[str] | None = None, *,
                others: Mapping[str, float] | None = None, client: Any = None,
                progress: Callable[[int], None] | None = None) -> GridResult:
    """Solve the fixed-parameter NLP at every point of a grid (:func:`grid_points`).

    With a Dask ``client`` the points run on its cluster, in chunks. The
    grid's size is checked first (:func:`check_grid_size`, at most
    :data:`MAX_GRID_POINTS` points), before any point is built or solved.
    """
    begin = time.perf_counter()
    chosen = tuple(names) if names is not None else problem.parametric.names
    axes, points = grid_points(problem, per_axis, chosen, others)
    outcomes = solve_points(problem, list(points), fixed=True, client=client,
                            progress=progress)
    objective = np.array([o.objective for o in outcomes])
    return GridResult(chosen, problem.parametric.names, axes, points, objective,
                      tuple(o.status for o in outcomes), time.perf_counter() - begin)
