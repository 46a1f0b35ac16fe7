"""Benchmark of the scheme enumeration and the validity check along a path.

Prints the median time of one enumeration (all 3003 passive sets) at the
paper's initial configuration and at random configurations, and of the check
of the 26 candidates along the 91 configurations of a trajectory.
Targets (2-core machine): <= 10 ms and <= 1 s.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np
from figures import record

from dualarm_opt.paper import paper_mechanism
from dualarm_opt.paper.robot import PAPER_MIN_SCORE
from dualarm_opt.schemes import check_schemes_along, enumerate_schemes


def median_ms(func: Callable[[], object], repeats: int = 50) -> float:
    func()  # warm up
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        func()
        times.append(time.perf_counter() - start)
    return float(np.median(times) * 1e3)


def main() -> None:
    robot = paper_mechanism()
    initial = robot.configuration("paper-initial")
    candidates = enumerate_schemes(robot, initial, min_score=PAPER_MIN_SCORE).candidates
    rng = np.random.default_rng(0)
    lower, upper = robot.lower_limits, robot.upper_limits
    path = rng.uniform(lower, upper, size=(91, 14))
    paper = median_ms(lambda: enumerate_schemes(robot, initial))
    general = median_ms(lambda: enumerate_schemes(robot, path[0]))
    along = median_ms(lambda: check_schemes_along(robot, candidates, path))
    record("enumeration, paper initial configuration", paper, "ms", 1.5)
    record("check of the candidates along a path", along, "ms", 1000.0)
    print(f"enumeration, paper initial configuration: {paper:.2f} ms (target <= 1.5 ms)")
    print(f"enumeration, random configuration:        {general:.2f} ms")
    print(f"check of {len(candidates)} candidates along {len(path)} configurations: "
          f"{along:.2f} ms (target <= 1000 ms)")


if __name__ == "__main__":
    main()
