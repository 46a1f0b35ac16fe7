"""Benchmark of the inverse dynamics: one limb per point, and every dynamic criterion of a study.

Prints medians of
- one limb's inverse dynamics per point (the Panda of ``dual-panda``, 1,000
  random points per call, compiled where a C compiler is present), beside
  Pinocchio's ``rnea`` on the same URDF when ``pin`` is installed (the peer);
- every dynamic criterion (``dyn_peak_torque``, ``dyn_rms_torque``,
  ``dyn_peak_power``, ``energy_J``) of the paper's 26 candidates along the
  IPOPT solution of trajectory z0 (91 points), with a 50 kg payload and
  3 kg motors: the closed-chain dynamics and the criteria, after IK.

Targets (2-core machine): <= 10 us per limb-point; <= 100 ms for the study.

Usage: ``python benchmarks/bench_dynamics.py [--repeat N]``
"""

from __future__ import annotations

import argparse
import platform
from datetime import date

import numpy as np
from figures import median_time, record

from dualarm_opt import Payload, get_mechanism
from dualarm_opt.paper.robot import PAPER_DEFAULTS
from dualarm_opt.paper.trajectories import paper_trajectory
from dualarm_opt.physics.dynamics import ChainDynamics, Motors
from dualarm_opt.physics.limb_dynamics import LimbDynamics
from dualarm_opt.physics.motion import joint_motion, scheme_indices
from dualarm_opt.selection import default_candidates, evaluate_criteria
from dualarm_opt.solvers import make_limb_solvers, solve_trajectory

DYNAMIC = ("dyn_peak_torque", "dyn_rms_torque", "dyn_peak_power", "energy_J")



def bench_limb(repeat: int) -> None:
    """One Panda limb: ours per point, and Pinocchio's rnea per point when available."""
    limb = get_mechanism("dual-panda").limbs[0]
    dynamics = LimbDynamics(limb)
    rng = np.random.default_rng(0)
    q, qd, qdd = (rng.uniform(-1.0, 1.0, (1000, 7)) for _ in range(3))
    ours = median_time(lambda: dynamics.forces(q, qd, qdd), repeat) / 1000 * 1e6
    record("limb inverse dynamics per point (Panda)", ours, "us", 10.0)
    line = f"limb inverse dynamics (Panda, compiled {dynamics.compiled}): {ours:.2f} us per point"
    try:
        import pinocchio as pin
    except ImportError:
        print(line + " (pin not installed: no peer)")
        return
    from importlib import resources

    with resources.as_file(resources.files("dualarm_opt") / "data" / "panda_arm.urdf") as path:
        model = pin.buildModelFromUrdf(str(path))
    data = model.createData()

    def peer() -> None:
        for k in range(1000):
            pin.rnea(model, data, q[k], qd[k], qdd[k])

    theirs = median_time(peer, repeat) / 1000 * 1e6
    print(f"{line}; Pinocchio rnea {theirs:.2f} us per point (from Python, one call a point); "
          f"ratio ours / pin {ours / theirs:.2f}")


def bench_study(repeat: int) -> None:
    """Every dynamic criterion of the paper's 26 candidates along z0, after IK."""
    paper = get_mechanism("paper")
    path = paper_trajectory("z0")
    ik = solve_trajectory(make_limb_solvers("exact", paper), path)
    candidates = default_candidates(paper, PAPER_DEFAULTS)
    q_values = scheme_indices(joint_motion(ik.q, path).acceleration_variance, candidates)
    chain = ChainDynamics(paper)
    payload, motors = Payload(mass_kg=50.0), Motors(mass_kg=3.0)

    def study() -> None:
        dynamics = chain.scheme_dynamics(candidates, ik.q, path.times_s, payload, motors)
        evaluate_criteria(candidates, DYNAMIC, q_values, dynamics=dynamics)

    median_ms = median_time(study, repeat) * 1e3
    record("dynamic criteria, 26 candidates x 91 points", median_ms, "ms", 100.0)
    print(f"{len(DYNAMIC)} dynamic criteria, {len(candidates)} candidates x {path.n_points} "
          f"points: median {median_ms:.1f} ms over {repeat} runs (target <= 100 ms)")


def main() -> None:
    parser = argparse.ArgumentParser(description="Time the inverse dynamics.")
    parser.add_argument("--repeat", type=int, default=20)
    args = parser.parse_args()
    print(f"{date.today()}, {platform.machine()}, {platform.python_version()}")
    bench_limb(args.repeat)
    bench_study(args.repeat)


if __name__ == "__main__":
    main()
