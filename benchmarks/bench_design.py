"""Benchmark of design by optimisation against the grid of fixed designs, in one run.

The paper robot, scheme 1 2 3 4 9 11 13 14, trajectory z0, objective
``q_paper``, ``l2_mm`` in [100, 400] and ``l3_mm`` in [150, 500] (the
issue's case; ``--four`` frees ``l1_mm`` and ``m_mm`` too, with a 7^4 grid).
The NLP (:func:`~dualarm_opt.design.design`, 8 starts) and the grid (the
same NLP with the parameters fixed at every grid point, started from the
``exact`` tracker there) run on the same local Dask cluster of ``--workers``
processes. Printed: each one's best objective and wall-clock time, the
objective ratio (NLP / grid best; target <= 1 + 1e-6) and the time ratio
(NLP / grid; target <= 0.1).

Usage: ``python benchmarks/bench_design.py [--per-axis 21] [--workers 2] [--four]``
"""

from __future__ import annotations

import argparse
import platform
from datetime import date

import numpy as np
from figures import record

from dualarm_opt.cluster import connect
from dualarm_opt.design import DesignProblem, design, design_setup
from dualarm_opt.design.grid import design_grid
from dualarm_opt.trajectory import get_trajectory

SCHEME = (1, 2, 3, 4, 9, 11, 13, 14)
TWO = {"l2_mm": (100.0, 400.0), "l3_mm": (150.0, 500.0)}
FOUR = {"l1_mm": (900.0, 1300.0), "m_mm": (100.0, 400.0), **TWO}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--per-axis", type=int, default=None,
                        help="grid points per parameter (default 21, or 7 with --four)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--four", action="store_true", help="all four paper lengths free")
    args = parser.parse_args()
    bounds = FOUR if args.four else TWO
    per_axis = args.per_axis or (7 if args.four else 21)
    trajectories = [get_trajectory("z0")]
    print(f"{date.today()} {platform.machine()} {platform.processor() or ''}, "
          f"{args.workers} workers, parameters {', '.join(bounds)}")
    with connect(workers=args.workers) as client:
        result = design("paper", trajectories, SCHEME, "q_paper", bounds, client=client)
        shown = ", ".join(f"{n} = {v:.2f}" for n, v in result.parameters.items())
        print(f"NLP : {result.objective:.6e} rad^2/s^4 at {shown} in {result.time_s:.1f} s "
              f"({sum(s.feasible for s in result.starts)} of {len(result.starts)} starts "
              "feasible)", flush=True)
        problem = DesignProblem(design_setup("paper", trajectories, SCHEME, "q_paper", bounds))
        grid = design_grid(problem, per_axis, client=client)
    best = grid.best
    grid_shown = ", ".join(f"{n} = {v:.2f}" for n, v in
                           zip(problem.parametric.names, grid.points[best], strict=True))
    feasible = int(np.isfinite(grid.objective).sum())
    print(f"grid: {grid.objective[best]:.6e} rad^2/s^4 at {grid_shown} in {grid.time_s:.1f} s "
          f"({feasible} of {len(grid.status)} points feasible)")
    print(f"own design (l2 = 200, l3 = 250 mm): {result.objective_default:.6e} with the NLP's "
          f"paths, re-evaluated optimum {result.reevaluated:.6e} (exact tracker)")
    objective_ratio = result.objective / grid.objective[best]
    time_ratio = result.time_s / grid.time_s
    label = "4 lengths" if args.four else "l2, l3"
    print(f"objective NLP / grid best: {objective_ratio:.3e} (target <= 1 + 1e-6: "
          f"{'pass' if objective_ratio <= 1 + 1e-6 else 'FAIL'})")
    print(f"time NLP / grid: {time_ratio:.3f} (target <= 0.1: "
          f"{'pass' if time_ratio <= 0.1 else 'FAIL'})")
    record(f"design ({label}) objective NLP / grid best", objective_ratio, "", 1 + 1e-6)
    record(f"design ({label}) time NLP / grid", time_ratio, "", 0.1)


if __name__ == "__main__":
    main()
