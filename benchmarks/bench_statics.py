"""Benchmark of the statics criteria: 26 candidates along a 91-point paper path, after IK.

Prints the median time of what :func:`~dualarm_opt.selection.select.select_scheme`
does after IK for the physical criteria: :func:`~dualarm_opt.physics.statics.path_statics`
(platform poses, central-difference rates, loads under a 50 kg payload,
singularity margin, transmission, speeds and power) and
:func:`~dualarm_opt.selection.criteria_result.evaluate_criteria` (every criterion, rankings,
Pareto set, recommendation) for the paper's 26 candidates along the IPOPT
solution of trajectory z0 (91 points). Target (2-core machine): <= 50 ms.

Usage: ``python benchmarks/bench_statics.py [--repeat N]``
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time
from datetime import date

from figures import record

from dualarm_opt.paper import paper_mechanism
from dualarm_opt.paper.robot import PAPER_MIN_SCORE
from dualarm_opt.paper.trajectories import paper_trajectory
from dualarm_opt.physics.motion import joint_motion, scheme_indices
from dualarm_opt.physics.statics import Payload, path_statics
from dualarm_opt.schemes import enumerate_schemes
from dualarm_opt.selection import CRITERION_REGISTRY, evaluate_criteria
from dualarm_opt.solvers import make_limb_solvers, solve_trajectory


def main() -> None:
    parser = argparse.ArgumentParser(description="Time the statics criteria.")
    parser.add_argument("--repeat", type=int, default=20)
    args = parser.parse_args()
    print(f"{date.today()}, {platform.machine()}, {platform.python_version()}")
    paper = paper_mechanism()
    path = paper_trajectory("z0")
    ik = solve_trajectory(make_limb_solvers("exact", paper), path)
    candidates = enumerate_schemes(paper, paper.configuration("paper-initial"),
                                   min_score=PAPER_MIN_SCORE).candidates
    static = tuple(n for n, c in CRITERION_REGISTRY.items() if not c.needs_dynamics)
    q_values = scheme_indices(joint_motion(ik.q, path).acceleration_variance, candidates)
    times = []
    for _ in range(args.repeat):
        start = time.perf_counter()
        statics = path_statics(paper, candidates, ik.q, path, Payload(mass_kg=50.0))
        evaluate_criteria(candidates, static, q_values, statics)
        times.append(time.perf_counter() - start)
    record("statics criteria, 26 candidates x 91 points", statistics.median(times) * 1e3, "ms",
           50.0)
    print(f"all {len(static)} static criteria, {len(candidates)} candidates x "
          f"{path.n_points} points: median "
          f"{statistics.median(times) * 1e3:.1f} ms over {args.repeat} runs (target <= 50 ms)")


if __name__ == "__main__":
    main()
