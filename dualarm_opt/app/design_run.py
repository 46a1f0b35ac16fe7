"""The ``design`` workflow: a design spec's optimum, and optionally a grid of fixed designs.

With a scheme in the spec, its optimal design; without one, every candidate's,
ranked (the best first; none feasible is an error). With a grid, the
fixed-design NLP on a square grid of the first two parameters, the others at
the optimum. The solves run on a local Dask cluster.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from dualarm_opt.app.progress import Progress, no_progress
from dualarm_opt.cluster import connect
from dualarm_opt.design import (
    CandidateDesign,
    DesignInfeasibleError,
    DesignProblem,
    DesignResult,
    design,
    design_candidates,
    design_setup,
)
from dualarm_opt.design.grid import GridResult, design_grid
from dualarm_opt.design.spec import DesignSpec
from dualarm_opt.mechanism import Mechanism
from dualarm_opt.mechanism.parameters import build_mechanism


@dataclass(frozen=True)
class DesignRun:
    """The optimal design, its mechanism, the ranked candidates and the grid.

    Attributes
    ----------
    result
        The optimal design (of the spec's scheme, or of the best candidate).
    ranked
        Without a scheme in the spec, every candidate's design, the best
        first; else empty.
    mechanism
        The mechanism at the optimal parameters.
    grid
        The grid of fixed designs, if one was asked for.
    grid_defaults
        With a grid, the parameters' defaults (the figure marks them); else empty.
    """

    result: DesignResult
    ranked: tuple[CandidateDesign, ...]
    mechanism: Mechanism
    grid: GridResult | None
    grid_defaults: dict[str, float]


def run_design(spec: DesignSpec, grid: int | None = None, workers: int | None = None,
               progress: Progress = no_progress) -> DesignRun:
    """Optimise ``spec``'s design, then solve a ``grid`` x ``grid`` grid if asked.

    ``workers`` are the processes of the local Dask cluster (default: the
    cores). Progress: the starts (of every candidate, a total not known in
    advance), then the grid's points.
    """
    with connect(workers=workers) as client:
        result, ranked, scheme = _optimum(spec, client, progress)
        found, defaults = (_grid(spec, scheme, result.parameters, grid, client, progress)
                           if grid is not None else (None, {}))
    return DesignRun(result, ranked, build_mechanism(spec.mechanism, result.parameters),
                     found, defaults)


def _optimum(spec: DesignSpec, client: Any, progress: Progress
             ) -> tuple[DesignResult, tuple[CandidateDesign, ...], tuple[int, ...]]:
    """The design of the spec's scheme, or of every candidate (ranked; the best first)."""
    options: dict[str, Any] = {"starts": spec.starts, "seed": spec.seed, "start": spec.start,
                               "min_margin": spec.min_margin, "limit_margin": spec.limit_margin,
                               "payload": spec.payload, "client": client}
    if spec.scheme is not None:
        with progress(spec.starts, "design starts", "start") as step:
            result = design(spec.mechanism, spec.trajectories, spec.scheme, spec.objective,
                            spec.parameters, progress=step, **options)
        return result, (), spec.scheme
    with progress(None, "candidates x starts", "start") as step:
        ranked = design_candidates(spec.mechanism, spec.trajectories, spec.objective,
                                   spec.parameters, progress=step, **options)
    if ranked[0].result is None:
        raise DesignInfeasibleError(f"no candidate scheme has a feasible design: "
                                    f"{ranked[0].error}", ())
    return ranked[0].result, ranked, ranked[0].scheme


def _grid(spec: DesignSpec, scheme: tuple[int, ...], optimum: dict[str, float], per_axis: int,
          client: Any, progress: Progress) -> tuple[GridResult, dict[str, float]]:
    """The fixed-design grid of the first two parameters (the others at the optimum)."""
    problem = DesignProblem(design_setup(
        spec.mechanism, spec.trajectories, scheme, spec.objective, spec.parameters,
        min_margin=spec.min_margin, limit_margin=spec.limit_margin, payload=spec.payload))
    shape = problem.parametric
    with progress(per_axis ** 2, "grid") as step:
        found = design_grid(problem, per_axis, shape.names[:2], others=optimum, client=client,
                            progress=step)
    return found, shape.values(shape.defaults)
