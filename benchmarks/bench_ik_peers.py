"""Cold-start IK against the Robotics Toolbox for Python's C++ ``ik_LM``, in one run.

The same seeded random reachable targets of the Panda (configurations drawn
uniformly within the joint limits, their forward kinematics as targets),
solved from the home configuration by this library's ``exact`` solver (its
compiled restart search) and by ``roboticstoolbox-python``'s ``ik_LM`` (C++,
``tol=5e-13``, its default 100 restarts, joint limits on), both loading the
same URDF, interleaved target by target (the order alternating), in one
thread. Success is judged for both by one independent forward kinematics,
Pinocchio's, at 1e-6 m and 1e-5 rad (the peer's accuracy) and at this
library's tolerances (1e-13 m, 1e-11 rad).

Printed: solve rates, false successes (a solver's own success that misses
the pose), median, mean and 99th percentile times, and the ratio of the medians
(ours / ik_LM; target <= 1.0). The peer is a benchmark-only extra:
``pip install ".[bench]"``.

Usage: ``python benchmarks/bench_ik_peers.py [--n 2000] [--seed 0]``
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from datetime import date
from functools import partial
from importlib import resources

import numpy as np
from figures import record

try:  # the benchmark-only extra: pip install ".[bench]"
    import pinocchio as pin
    import roboticstoolbox as rtb
except ImportError as missing:  # pragma: no cover - reported, not failed
    pin = rtb = None
    MISSING: str | None = f"{missing.name} is not installed: pip install \".[bench]\""
else:
    MISSING = None

from dualarm_opt.mechanism import get_mechanism
from dualarm_opt.mechanism.limb_model import LimbModel
from dualarm_opt.rotations import rotation_angles
from dualarm_opt.solvers import make_solver
from dualarm_opt.solvers.restarts import sampling_bounds

TIP = "panda_link8"
#: Pose tolerances of the judgement: the peer's accuracy, and this library's [m], [rad].
LOOSE, TIGHT = (1e-6, 1e-5), (1e-13, 1e-11)


class IndependentFK:
    """Pinocchio's forward kinematics of the URDF's tip link [m]."""

    def __init__(self, urdf: str) -> None:
        self.model = pin.buildModelFromUrdf(urdf)
        self.data = self.model.createData()
        self.frame = self.model.getFrameId(TIP)

    def errors(self, q: np.ndarray, position_m: np.ndarray,
               rotation: np.ndarray) -> tuple[float, float]:
        """Position [m] and angle [rad] between the tip at ``q`` and the target."""
        pin.framesForwardKinematics(self.model, self.data, q)
        placement = self.data.oMf[self.frame]
        return (float(np.linalg.norm(placement.translation - position_m)),
                float(rotation_angles(placement.rotation[None], rotation[None])[0]))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=2000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    if MISSING is not None:
        print(f"skipped: {MISSING}")
        return
    with resources.as_file(resources.files("dualarm_opt") / "data" / "panda_arm.urdf") as urdf:
        robot = rtb.Robot.URDF(str(urdf), gripper=TIP)
        reference = IndependentFK(str(urdf))
    peer = robot.ets(end=TIP)  # built once: the peer's fastest call, as ours is built once
    mechanism = get_mechanism("dual-panda")
    model = LimbModel(mechanism, 0)
    ours = make_solver("exact", model)
    home = mechanism.home_configuration[mechanism.limb_slices[0]]
    rng = np.random.default_rng(args.seed)
    bounds = sampling_bounds(model.lower_limits, model.upper_limits)
    times = {"ours": [], "ik_LM": []}
    solved = {(name, tol): 0 for name in times for tol in ("loose", "tight")}
    false = dict.fromkeys(times, 0)
    for k in range(args.n):
        position_mm, rotation = model.arm_fk(rng.uniform(*bounds))
        target = np.eye(4)
        target[:3, :3], target[:3, 3] = rotation, position_mm / 1e3
        runs = [("ours", partial(ours.solve, position_mm, rotation, home, seed=k)),
                ("ik_LM", partial(peer.ik_LM, target, q0=home, tol=5e-13, joint_limits=True))]
        for name, run in runs if k % 2 == 0 else runs[::-1]:
            start = time.perf_counter()
            out = run()
            times[name].append(1e3 * (time.perf_counter() - start))
            q, claimed = out.q, out.success
            position_error, angle = reference.errors(np.asarray(q), position_mm / 1e3, rotation)
            for tol, (p_tol, r_tol) in (("loose", LOOSE), ("tight", TIGHT)):
                solved[name, tol] += position_error <= p_tol and angle <= r_tol
            false[name] += claimed and not (position_error <= LOOSE[0] and angle <= LOOSE[1])
    print(f"{date.today()}, {platform.machine()} {platform.processor()}, "
          f"{os.cpu_count()} cores, Python {platform.python_version()}, "
          f"roboticstoolbox-python {rtb.__version__}, {args.n} Panda targets")
    for name, values in times.items():
        print(f"{name:>6}: solved {100 * solved[name, 'loose'] / args.n:.2f} % at 1e-6 m, "
              f"{100 * solved[name, 'tight'] / args.n:.2f} % at 1e-13 m; "
              f"{false[name]} false successes; median {np.median(values):.3f} ms, "
              f"mean {np.mean(values):.3f} ms, p99 {np.percentile(values, 99):.3f} ms")
    ratio = float(np.median(times["ours"]) / np.median(times["ik_LM"]))
    print(f"median ours / ik_LM: {ratio:.2f} (target <= 1.0)")
    record("cold start median, ours / ik_LM (Panda)", ratio, "", 1.0)
    record("cold start p99 (Panda)", float(np.percentile(times["ours"], 99)), "ms", 2.0)
    record("cold start solve rate at 1e-13 m (Panda)",
           100 * solved["ours", "tight"] / args.n, "%", 99.9, larger_is_better=True)


if __name__ == "__main__":
    main()
