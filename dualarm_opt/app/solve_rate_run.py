"""The ``solve-rate`` workflow: a solver's cold-start solve rate on random targets of one limb.

Every solver that takes a time budget per target (its ``budget_ms`` option,
:func:`~dualarm_opt.solvers.registry.solver_option_names`: ``exact``,
``ipopt``) gets the one of the options; the others take none.
"""

from __future__ import annotations

from dataclasses import dataclass

from dualarm_opt.app.progress import Progress, no_progress
from dualarm_opt.app.study import Study
from dualarm_opt.solvers import make_solver
from dualarm_opt.solvers.registry import solver_option_names
from dualarm_opt.solvers.solve_rate import SolveRate, limb_index, measure_solve_rate


@dataclass(frozen=True)
class SolveRateOptions:
    """Which limb, which solver, how many targets.

    Attributes
    ----------
    limb
        The limb's name (default: the first limb).
    solver
        A registered solver.
    n
        Number of random reachable targets.
    seed
        Seed of the targets.
    budget_ms
        Cold-start time budget per target [ms] of the solvers that take one.
    """

    limb: str | None = None
    solver: str = "exact"
    n: int = 10_000
    seed: int = 0
    budget_ms: float = 50.0


def run_solve_rate(study: Study, options: SolveRateOptions,
                   progress: Progress = no_progress) -> SolveRate:
    """Measure the solve rate ``options`` describe on a limb of ``study``.

    An unknown limb fails before any solver is built; one ``progress`` step
    per target.
    """
    limb_index(study.mechanism, options.limb)
    solver_options = ({"budget_ms": options.budget_ms}
                      if "budget_ms" in solver_option_names(options.solver) else {})
    with progress(options.n, f"{options.solver} solve rate") as step:
        return measure_solve_rate(
            study.mechanism, lambda model: make_solver(options.solver, model, **solver_options),
            limb=options.limb, n=options.n, seed=options.seed, progress=step)
