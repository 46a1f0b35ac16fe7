"""Benchmark of trees with loop closures: loading, assembly and schemes of every robot folder.

Usage: ``python benchmarks/bench_trees.py [ROBOTS]`` with ROBOTS a folder of robot
folders (``robot.urdf`` and ``robot.yaml`` each, as example-parallel-robots'
``robots/``; default ``tests/data/gepetto``). Prints, per robot, its table row as
``dualarm-opt schemes`` computes it (joints, loops, closure rows and rank, mobility,
output mobility, idle motions, the designers' motors' verdict) and the medians of
loading, assembly and ranking the 10 best schemes (warm), of the assembly by the
Pinocchio-only reference of the tests (``tests/reference_closed_loop.py``, its own
Levenberg-Marquardt on Pinocchio's frame Jacobians: the same job by a peer, the
ratio quoted), and of a whole ``dualarm-opt schemes --mechanism DIR --json`` process.
Then, along an output path per robot (:data:`MOTION`): the closed-loop IK per
point by Newton and by IPOPT, the FK from the designers' motors per point,
and a whole ``dualarm-opt select`` process (targets: 0.2 ms per IK point on the
Delta, 1 ms on ``digit_like``, 10 s for ``select`` on ``digit_like``).

For ``wl16_like`` in ``all`` mode (42 joints, mobility 12, C(42, 12) = 1.1e10 sets)
and the six Pandas as a tree (``tests/data/six_panda.toml`` through
:func:`~dualarm_opt.mechanism.tree.from_limbs.limbs_tree`), the best and the top 10
against the targets of 1 s and 1 GiB, checked by a one-swap certificate and by
random valid sets (``bench_matroid.py``'s checks): no enumeration can run there.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import time
import tracemalloc
import warnings
from pathlib import Path

import numpy as np
from bench_matroid import one_swap_ok, sampled_ok
from figures import median_time, record

from dualarm_opt.home.assembly import AssemblyError, assemble
from dualarm_opt.mechanism import load_mechanism
from dualarm_opt.mechanism.tree import TreeMechanism, limbs_tree, load_robot_folder
from dualarm_opt.physics.closed_loop_fk import forward_kinematics
from dualarm_opt.schemes import tie_keys
from dualarm_opt.schemes.tree_schemes import RANK_SEARCH_LIMIT, rank_tree_schemes
from dualarm_opt.solvers.closed_loop import (
    ClosedLoopProblem,
    solve_output_path_ipopt,
    track_output_path,
)
from dualarm_opt.trajectory.output_paths import output_path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
import reference_closed_loop as pinocchio_reference  # noqa: E402

DEFAULT_ROBOTS = ROOT / "tests" / "data" / "gepetto"
SIX_PANDA = ROOT / "tests" / "data" / "six_panda.toml"
#: Repeats of each warm timing, and whole processes timed per robot.
REPEAT, PROCESSES = 5, 3


def _process_seconds(folder: Path) -> float:
    """Median wall time of a whole ``dualarm-opt schemes --mechanism DIR --json`` process."""
    walls = []
    for _ in range(PROCESSES):
        start = time.perf_counter()
        subprocess.run([sys.executable, "-m", "dualarm_opt.cli", "schemes", "--mechanism",
                        str(folder), "--json"], check=True, capture_output=True)
        walls.append(time.perf_counter() - start)
    return statistics.median(walls)


def _verdict(tree: TreeMechanism, q: np.ndarray) -> tuple[str, str]:
    result = rank_tree_schemes(tree, q, k=10)
    a, d = result.analysis, result.designers
    out = "-" if a.output_mobility is None else f"{a.output_mobility} / {a.idle}"
    if d is None:
        verdict = "none named"
    elif d.valid:
        rank = d.rank or f"> {RANK_SEARCH_LIMIT}"
        verdict = f"{len(d.joints)}: valid ({result.mode}), rank {rank}"
    else:
        verdict = f"{len(d.joints)}: not valid ({result.mode}): {d.reason}"
    return (f"{tree.n_joints} | {len(tree.loops)} | {a.closure_rows} | {a.closure_rank} | "
            f"{a.mobility} | {tree.output_frame or '-'} | {out}"), verdict


def robot_rows(robots: Path) -> None:
    """One table row and the timings of every robot folder under ``robots``."""
    warnings.simplefilter("ignore", UserWarning)  # a file's own oddities: once in the CLI
    print("| robot | joints | loops | closure rows | rank | mobility | output frame | "
          "output mobility / idle | designers' motors | load | assemble | pinocchio "
          "assembly (ratio) | top 10 | process |")
    print("|" + "---|" * 14)
    for folder in sorted(p for p in robots.iterdir() if (p / "robot.yaml").is_file()):
        try:
            tree = load_robot_folder(folder)
            q = assemble(tree).configuration
        except Exception as exc:  # every failure is a row of the table
            print(f"| {folder.name} | {type(exc).__name__}: {str(exc).splitlines()[0][:120]} |")
            continue
        load = median_time(lambda f=folder: load_robot_folder(f), REPEAT)
        assembly = median_time(lambda t=tree: assemble(t), REPEAT)
        peer = _peer_seconds(folder)
        top = median_time(lambda t=tree, q=q: rank_tree_schemes(t, q, k=10), REPEAT)
        row, verdict = _verdict(tree, q)
        ratio = "-" if peer is None else f"{peer * 1e3:.1f} ms ({assembly / peer:.2f})"
        print(f"| {folder.name} | {row} | {verdict} | {load * 1e3:.0f} ms | "
              f"{assembly * 1e3:.1f} ms | {ratio} | {top * 1e3:.1f} ms | "
              f"{_process_seconds(folder):.2f} s |")
        record(f"{folder.name}: assembly", assembly, "s", None)
        record(f"{folder.name}: top 10 schemes", top, "s", None)


def _peer_seconds(folder: Path) -> float | None:
    """The Pinocchio reference's assembly of the same files, median [s] (None if it fails)."""
    try:
        robot = pinocchio_reference.load_pinocchio(folder)
        return median_time(lambda: pinocchio_reference.closing_configuration(robot), REPEAT)
    except Exception:  # a robot the reference cannot load: no peer figure
        return None


def at_scale(name: str, tree: TreeMechanism, q: np.ndarray) -> None:
    """The best and top 10 in ``all`` mode, their memory, the one-swap and sampled checks."""
    for k in (1, 10):
        seconds = median_time(lambda k=k: rank_tree_schemes(tree, q, mode="all", k=k), REPEAT)
        tracemalloc.start()
        result = rank_tree_schemes(tree, q, mode="all", k=k)
        peak = tracemalloc.get_traced_memory()[1] / 2**20
        tracemalloc.stop()
        what = "best" if k == 1 else "top 10"
        record(f"{name}, {what} (all mode)", seconds, "s", 1.0)
        print(f"{name}, {what:6} (all mode, mobility {result.analysis.mobility}): "
              f"{seconds * 1e3:.1f} ms warm with the count ({result.parts_solved} parts), "
              f"tracemalloc peak {peak:.1f} MiB (target <= 1 s, 1 GiB)")
    matroid = result.analysis.matroid("all")
    keys = tie_keys(tree.joint_scores)
    ranked = list(result.schemes)
    swap = one_swap_ok(matroid, keys, ranked, None)
    sampled, valid = sampled_ok(matroid, keys, ranked, None, np.random.default_rng(20261224))
    count = result.count.estimate
    assert count is not None
    print(f"    one-swap check {'passes' if swap else 'FAILS'}; sampled check ({valid:,} "
          f"valid random sets) {'passes' if sampled else 'FAILS'}; valid sets about "
          f"{count.estimate:.3g} (95 %: {count.low:.3g} to {count.high:.3g}) of "
          f"{result.count.candidates:,}")


#: The output paths of the motion figures: (robot, path), each followable from the assembly.
MOTION = (("robot_delta", "line:0,-5,0"), ("cassie_like", "line:20,0,30"),
          ("digit_like", "line:10,10,10"), ("wl16_like", "line:0,0,20"))


def motion(robots: Path) -> None:
    """Closed-loop IK and FK per point (warm, the problem built), and a whole ``select``."""
    for name, spec in MOTION:
        folder = robots / name
        if not (folder / "robot.yaml").is_file():
            continue
        tree = load_robot_folder(folder)
        q0 = assemble(tree).configuration
        targets = output_path(tree, q0, spec).targets
        problem = ClosedLoopProblem(tree, q0, "position")
        path = track_output_path(problem, q0, targets)
        m = len(path.q)
        newton = median_time(lambda p=problem, q=q0, t=targets: track_output_path(p, q, t),
                             REPEAT) / m
        ipopt = median_time(lambda p=problem, q=q0, t=targets: solve_output_path_ipopt(p, q, t),
                            REPEAT) / m
        motors = list(tree.motors)
        fk = median_time(lambda t=tree, q=q0, a=motors, v=path.q[:, motors]:
                         forward_kinematics(t, a, v, q), REPEAT) / m
        start = time.perf_counter()
        subprocess.run([sys.executable, "-m", "dualarm_opt.cli", "select", "--mechanism",
                        str(folder), "--trajectory", spec], check=True, capture_output=True)
        select = time.perf_counter() - start
        record(f"{name}: closed-loop IK per point (newton)", newton, "s", None)
        print(f"{name} along {spec} ({m} points): IK {newton * 1e3:.2f} ms per point by "
              f"Newton, {ipopt * 1e3:.2f} ms by IPOPT (ratio {ipopt / newton:.1f}); FK from "
              f"the designers' motors {fk * 1e3:.2f} ms per point; a whole select process "
              f"{select:.2f} s")


def main() -> None:
    robots = Path(sys.argv[1]) if len(sys.argv) > 1 else DEFAULT_ROBOTS
    print(f"{time.strftime('%Y-%m-%d %H:%M')}, load average (1, 5, 15 min): "
          + ", ".join(f"{v:.2f}" for v in os.getloadavg()))
    robot_rows(robots)
    motion(robots)
    wl16 = robots / "wl16_like"
    if (wl16 / "robot.yaml").is_file():
        tree = load_robot_folder(wl16)
        try:
            at_scale("wl16_like", tree, assemble(tree).configuration)
        except AssemblyError as exc:
            print(f"wl16_like: {exc}")
    six = limbs_tree(load_mechanism(SIX_PANDA))
    at_scale("six Pandas (tree)", six, six.home_configuration)


if __name__ == "__main__":
    main()
