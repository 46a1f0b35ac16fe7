"""Benchmark of the IK solvers on the full paper study.

For each solver: build time, per-point median solve time (one arm, one point)
and the total of the paper study, 2 trajectories x 91 points x 2 arms = 364
solves (the median of 5 runs, one run for pso), with the accuracy reached and
the closure gap between the two arms' platforms. Targets (2-core machine),
per arm-point through ``solve_trajectory`` with every check: exact <= 0.25 ms,
analytic <= 0.05 ms (``ipopt``, IPOPT at every point, is the cross-check, with no
target). Then the exact tracker on the dual Panda's panda-arc: ``exact``
(Newton's iteration, IPOPT where it fails) against ``exact`` with
``newton=False`` (IPOPT alone) and ``ipopt`` (IPOPT on every point from Newton's),
interleaved; target <= 0.1 ms per arm-point.

Usage: ``python benchmarks/bench_ik.py [solver ...]``
"""

from __future__ import annotations

import sys
import time

import numpy as np
from figures import record

from dualarm_opt.mechanism import Mechanism, get_mechanism
from dualarm_opt.paper import paper_mechanism
from dualarm_opt.paper.trajectories import PAPER_TRAJECTORIES, paper_trajectory
from dualarm_opt.solvers import SOLVERS, make_limb_solvers, solve_trajectory
from dualarm_opt.trajectory import from_poses, get_trajectory

VARIANTS = {"pso-full-pose": ("pso", {"objective": "full-pose"})}
#: Targets per arm-point through solve_trajectory [ms].
TARGETS_MS = {"exact": 0.25, "analytic": 0.05}


def bench(name: str, robot: Mechanism) -> None:
    start = time.perf_counter()
    registered, options = VARIANTS.get(name, (name, {}))
    solver = make_limb_solvers(registered, robot, **options)
    build = time.perf_counter() - start
    # One untimed solve first: the libraries imported on first use (scipy for the
    # rotation checks) and the mapped checks are paid once per process, not per study.
    solve_trajectory(solver, from_poses(paper_trajectory("z0").centres_mm[:4]),
                     raise_on_failure=False)
    per_solve, pos, rot, gaps, totals = [], [], [], [], []
    for _ in range(1 if registered == "pso" else 5):
        totals.append(0.0)
        for traj in PAPER_TRAJECTORIES:
            start = time.perf_counter()
            solve_trajectory(solver, paper_trajectory(traj), raise_on_failure=False)
            totals[-1] += time.perf_counter() - start
    total = float(np.median(totals))
    for traj in PAPER_TRAJECTORIES:
        result = solve_trajectory(solver, paper_trajectory(traj), raise_on_failure=False)
        per_solve.append(result.solve_time_s.ravel())
        pos.append(result.position_error_mm.ravel())
        rot.append(result.orientation_error_rad.ravel())
        gaps.append(result.closure_gap_mm)
        failed = int((~result.success).sum())
        if failed:
            print(f"  {name} {traj}: pose not reached in {failed} of {result.success.size} "
                  "solves")
    times, p, r = np.concatenate(per_solve), np.concatenate(pos), np.concatenate(rot)
    if name in TARGETS_MS:
        record(f"{name} per arm-point through solve_trajectory", total / times.size * 1e3, "ms",
               TARGETS_MS[name])
    print(f"{name:>13}: build {build * 1e3:7.1f} ms | per point median "
          f"{np.median(times) * 1e3:7.3f} ms | study (364 solves) {total:7.3f} s | "
          f"position error max {p.max():.2e} mm, "
          f"median {np.median(p):.2e} mm | orientation error max {r.max():.2e} rad, "
          f"median {np.median(r):.2e} rad | closure gap max {np.concatenate(gaps).max():.2e} mm")


def bench_single_arm(robot: Mechanism) -> None:
    """Median time of one single-arm ``solve`` call along z0, each warm-started."""
    solver = make_limb_solvers("exact", robot).solvers[0]
    traj = paper_trajectory("z0")
    targets_p, targets_r = robot.limb_targets(traj.centres_mm, traj.rotations)
    q = robot.limbs[0].home
    times = []
    for p, r in zip(targets_p[:, 0], targets_r[:, 0], strict=True):
        result = solver.solve(p, r, q)
        times.append(result.solve_time_s)
        q = result.q
    print(f"exact single-arm solve(): median {np.median(times) * 1e3:.3f} ms "
          f"(the trajectory call solves both arms in one NLP per point)")


def bench_exact_tracker(repeat: int = 5) -> None:
    """The dual Panda along panda-arc: the Newton tracker against IPOPT alone, interleaved."""
    panda, path = get_mechanism("dual-panda"), get_trajectory("panda-arc")
    solvers = {"newton": make_limb_solvers("exact", panda),
               "IPOPT alone": make_limb_solvers("exact", panda, newton=False),
               "ipopt": make_limb_solvers("ipopt", panda)}
    times: dict[str, list[float]] = {name: [] for name in solvers}
    paths = {}
    for _ in range(repeat):
        for name, solver in solvers.items():
            start = time.perf_counter()
            paths[name] = solve_trajectory(solver, path).q
            times[name].append(time.perf_counter() - start)
    arm_points = path.n_points * len(panda.limbs)
    per = {name: 1e3 * float(np.median(t)) / arm_points for name, t in times.items()}
    record("exact tracker per arm-point (dual Panda)", per["newton"], "ms", 0.1)
    print(f"dual Panda panda-arc, {arm_points} arm-points, median of {repeat}: Newton tracker "
          f"{per['newton']:.3f} ms per arm-point, IPOPT alone {per['IPOPT alone']:.3f} ms "
          f"(ratio {per['newton'] / per['IPOPT alone']:.3f}), ipopt {per['ipopt']:.3f} ms "
          f"(ratio {per['newton'] / per['ipopt']:.3f}); paths equal to "
          f"{np.abs(paths['newton'] - paths['IPOPT alone']).max():.1e} rad and "
          f"{np.abs(paths['newton'] - paths['ipopt']).max():.1e} rad")


def main() -> None:
    robot = paper_mechanism()
    if not sys.argv[1:]:
        bench_single_arm(robot)
        bench_exact_tracker()
    for name in sys.argv[1:] or [*sorted(SOLVERS), *VARIANTS]:
        bench(name, robot)


if __name__ == "__main__":
    main()
