"""Benchmark of the statics criteria: 26 candidates along a 91-point paper path, after IK.

Prints the median time of :func:`~dualarm_opt.statics.scheme_statics` (loads under a
50 kg payload, singularity margin, transmission, speeds and power) for the
paper's 26 candidates along the IPOPT solution of trajectory z0. Target
(2-core machine): <= 50 ms.

Usage: ``python benchmarks/bench_statics.py [--repeat N]``
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time
from datetime import date

from dualarm_opt.mechanism import paper_mechanism
from dualarm_opt.metrics import joint_motion
from dualarm_opt.screws import enumerate_schemes
from dualarm_opt.solvers import make_limb_solvers, solve_trajectory
from dualarm_opt.statics import Payload, scheme_statics
from dualarm_opt.trajectory import paper_trajectory


def main() -> None:
    parser = argparse.ArgumentParser(description="Time the statics criteria.")
    parser.add_argument("--repeat", type=int, default=20)
    args = parser.parse_args()
    print(f"{date.today()}, {platform.machine()}, {platform.python_version()}")
    paper = paper_mechanism()
    path = paper_trajectory("z0")
    ik = solve_trajectory(make_limb_solvers("ipopt", paper), path)
    velocity = joint_motion(ik.q_rad, path).velocity_rad_s
    candidates = enumerate_schemes(paper, paper.configuration("paper-initial")).candidates
    q = ik.q_rad[:-1]
    centres, rotations = paper.platform_poses(q)
    times = []
    for _ in range(args.repeat):
        start = time.perf_counter()
        scheme_statics(paper, candidates, q, centres[:, 0], rotations[:, 0],
                       Payload(mass_kg=50.0), joint_rates=velocity)
        times.append(time.perf_counter() - start)
    print(f"{len(candidates)} candidates x {q.shape[0]} points: median "
          f"{statistics.median(times) * 1e3:.1f} ms over {args.repeat} runs (target <= 50 ms)")


if __name__ == "__main__":
    main()
