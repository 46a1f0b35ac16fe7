"""Cold-start solve rate on random reachable targets, for every limb of every built-in mechanism.

For each limb: ``n`` configurations drawn uniformly within its limits, their FK
as targets, each solved from the limb's home configuration (what
``dualarm-opt solve-rate`` does). Prints the solve rate, time percentiles and
the error percentiles of the successes. Targets for ``exact`` (2-core
machine): solve rate >= 99.5 %, errors <= 1e-9 mm and 1e-10 rad, median
<= 0.15 ms, 99th percentile <= 2 ms. Then the PSO with the paper objective and
with the full pose on fewer targets (it takes about 90 ms a solve), and
``exact`` on unreachable targets (beyond the reach, and within reach but only
outside the limits), which must all fail within the budget.

Usage: ``python benchmarks/bench_ik_random.py [--n N] [--pso-n N] [--budget-ms B]``
"""

from __future__ import annotations

import argparse
import platform
import time
from datetime import date

import numpy as np
from figures import record

from dualarm_opt.mechanism import BUILTIN_MECHANISMS, get_mechanism
from dualarm_opt.mechanism.limb_model import LimbModel
from dualarm_opt.report.solve_rate import solve_rate_text
from dualarm_opt.solvers import make_solver
from dualarm_opt.solvers.solve_rate import measure_solve_rate


def unreachable(budget_ms: float, n: int) -> None:
    """Paper arm: targets beyond the reach and targets reachable only outside the limits."""
    model = LimbModel(get_mechanism("paper"), 0)
    solver = make_solver("exact", model, budget_ms=budget_ms)
    rng = np.random.default_rng(1)
    _, rotation = model.arm_fk(model.home_configuration)
    cases = {"beyond the reach": [], "outside the limits": []}
    for _ in range(n):
        far = rng.normal(size=3)
        cases["beyond the reach"].append(far / np.linalg.norm(far) * 5000.0)
        # Behind the base (t1 = pi is outside |t1| <= pi/2), within reach.
        cases["outside the limits"].append(np.array([-2500.0, rng.uniform(-300, 300), 500.0]))
    for name, targets in cases.items():
        times, failed = [], 0
        for k, target in enumerate(targets):
            start = time.perf_counter()
            result = solver.solve(target, rotation, model.home_configuration, seed=k)
            times.append(1e3 * (time.perf_counter() - start))
            failed += not result.success
        print(f"  unreachable, {name}: {failed} of {n} reported as failures, time median "
              f"{np.median(times):.1f} ms, max {max(times):.1f} ms (budget {budget_ms:g} ms)")


def main() -> None:
    parser = argparse.ArgumentParser(description="Cold-start IK solve rates.")
    parser.add_argument("--n", type=int, default=10_000)
    parser.add_argument("--pso-n", type=int, default=200)
    parser.add_argument("--budget-ms", type=float, default=50.0)
    args = parser.parse_args()
    print(f"{date.today()}, {platform.machine()}, {platform.python_version()}")
    for name in BUILTIN_MECHANISMS:
        mechanism = get_mechanism(name)
        for limb in mechanism.limbs:
            result = measure_solve_rate(
                mechanism, lambda m: make_solver("exact", m, budget_ms=args.budget_ms),
                limb=limb.name, n=args.n)
            summary = result.summary()
            record(f"exact cold-start solve rate, {name} {limb.name}",
                   100 * summary["solve_rate"], "%", 99.5, larger_is_better=True)
            record(f"exact cold-start median time, {name} {limb.name}",
                   summary["time_ms"]["p50"], "ms", 0.15)
            record(f"exact cold-start p99 time, {name} {limb.name}",
                   summary["time_ms"]["p99"], "ms", 2.0)
            print(f"[{name}] " + " | ".join(solve_rate_text(summary)))
    for objective in ("paper", "full-pose"):
        result = measure_solve_rate(
            get_mechanism("paper"), lambda m, o=objective: make_solver("pso", m, objective=o),
            n=args.pso_n)
        print(f"[paper, pso {objective}] " + " | ".join(solve_rate_text(result.summary())))
    unreachable(args.budget_ms, 50)


if __name__ == "__main__":
    main()
