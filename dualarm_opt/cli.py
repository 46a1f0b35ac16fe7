"""Command-line interface ``dualarm-opt``.

Bad input ends with one line on stderr and exit code 2, a failed computation
(for example an unreachable trajectory point) with exit code 1; never a traceback.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any, NoReturn

import numpy as np
from tqdm import tqdm

from dualarm_opt.exceptions import DualArmOptError, IKFailedError, UnknownNameError
from dualarm_opt.model import N_JOINTS, DualArmRobot, FloatArray, load_configuration
from dualarm_opt.screws import (
    DEFAULT_MIN_SCORE,
    DEFAULT_PER_ARM,
    InputScheme,
    SchemeEnumeration,
    enumerate_schemes,
)
from dualarm_opt.selection import (
    STOCHASTIC_SOLVERS,
    SelectionResult,
    best_labels,
    q_table,
    select_scheme,
)
from dualarm_opt.solvers import SOLVERS, TrajectoryIKResult, make_solver, solve_trajectory
from dualarm_opt.study import run_paper_study
from dualarm_opt.trajectory import PAPER_POINTS, PAPER_TRAJECTORIES, get_trajectory

PROG = "dualarm-opt"
#: Default worker processes: the machine's cores, at most 2 (2 solvers x seeds per trajectory).
DEFAULT_WORKERS = max(1, min(2, os.cpu_count() or 1))
NAMED_CONFIGURATIONS: dict[str, Callable[[DualArmRobot], FloatArray]] = {
    "paper-initial": lambda robot: robot.initial_configuration(),
}


class CliError(DualArmOptError):
    """A command-line argument is invalid."""


def _configuration(robot: DualArmRobot, spec: str) -> FloatArray:
    if spec in NAMED_CONFIGURATIONS:
        return NAMED_CONFIGURATIONS[spec](robot)
    if spec.endswith(".json"):
        return load_configuration(spec)
    raise UnknownNameError("configuration", spec, [*NAMED_CONFIGURATIONS, "FILE.json"])


def scheme_json(scheme: InputScheme) -> dict[str, Any]:
    """JSON form of a scheme: 1-based joints and score."""
    return {"joints": list(scheme.joints), "score": scheme.score}


def scheme_table(
    schemes: Sequence[InputScheme], extra: Mapping[str, Sequence[str]] | None = None
) -> str:
    """Plain-text table of schemes: joints, paper labels, score and extra columns."""
    extra = extra or {}
    header = f"{'#':>3}  {'joints':<27}  {'labels':<31}  {'score':>5}"
    header += "".join(f"  {name:>14}" for name in extra)
    lines = [header, "-" * len(header)]
    for k, s in enumerate(schemes):
        joints = " ".join(f"{j:>2}" for j in s.joints)
        row = f"{k + 1:>3}  {joints:<27}  {s.label:<31}  {s.score:>5}"
        row += "".join(f"  {values[k]:>14}" for values in extra.values())
        lines.append(row)
    return "\n".join(lines)


def enumeration_summary(result: SchemeEnumeration) -> str:
    """Counts and Table-2-like listing of an enumeration."""
    return "\n".join(
        [
            f"passive sets tried:    {result.n_subsets}",
            f"rank-6 passive sets:   {result.rank6_count}   (paper: 158)",
            f"balanced ({result.per_limb} per arm):  {len(result.balanced)}   "
            "(paper, 4 per arm: 58)",
            f"candidates (>= {result.min_score}):   {len(result.candidates)}   (paper, >= 44: 26)",
            "",
            "Balanced schemes (Table 2 order):",
            scheme_table(
                result.balanced,
                {"conditioning": [f"{result.conditioning[s]:.3e}" for s in result.balanced]},
            ),
        ]
    )


def _cmd_schemes(args: argparse.Namespace) -> int:
    robot = DualArmRobot()
    result = enumerate_schemes(
        robot, _configuration(robot, args.configuration),
        min_score=args.min_score, per_arm=args.per_arm,
    )
    if args.json:
        print(json.dumps({
            "configuration_rad": np.asarray(result.configuration_rad).tolist(),
            "n_subsets": result.n_subsets,
            "rank6_count": result.rank6_count,
            "balanced": [scheme_json(s) for s in result.balanced],
            "candidates": [scheme_json(s) for s in result.candidates],
        }, indent=2))
    else:
        print(enumeration_summary(result))
    return 0


@contextmanager
def progress_bar(total: int, description: str) -> Iterator[Callable[[int], None]]:
    """A tqdm progress bar on stderr (hidden when stderr is not a terminal)."""
    with tqdm(total=total, desc=description, unit="pt", file=sys.stderr, disable=None,
              leave=False) as bar:
        yield lambda _index: bar.update(1)


def ik_summary(result: TrajectoryIKResult) -> dict[str, Any]:
    """Accuracy and timing figures of a trajectory solve."""
    times = result.solve_time_s.sum(axis=1)
    return {
        "solver": result.solver,
        "trajectory": result.trajectory.name,
        "points": result.trajectory.n_points,
        "all_success": result.all_success,
        "position_error_mm": {"max": float(result.position_error_mm.max()),
                              "median": float(np.median(result.position_error_mm))},
        "orientation_error_rad": {"max": float(result.orientation_error_rad.max()),
                                  "median": float(np.median(result.orientation_error_rad))},
        "time_s": {"total": float(times.sum()), "per_point_median": float(np.median(times))},
    }


def write_joint_csv(path: str, q_rad: FloatArray) -> None:
    """Write joint angles (n, 14) [rad] as CSV with a header ``point,q1_rad,...``."""
    header = "point," + ",".join(f"q{j + 1}_rad" for j in range(N_JOINTS))
    rows = np.column_stack([np.arange(q_rad.shape[0]), q_rad])
    try:
        np.savetxt(path, rows, delimiter=",", header=header, comments="",
                   fmt=["%d"] + ["%.17g"] * N_JOINTS)
    except OSError as exc:
        raise CliError(f"cannot write {path}: {exc}") from exc


def _cmd_ik(args: argparse.Namespace) -> int:
    if args.out and not Path(args.out).resolve().parent.is_dir():
        raise CliError(f"cannot write {args.out}: its folder does not exist")
    robot = DualArmRobot()
    trajectory = get_trajectory(args.trajectory)
    solver = make_solver(args.solver, robot)
    with progress_bar(trajectory.n_points, f"{args.solver} {trajectory.name}") as step:
        result = solve_trajectory(solver, trajectory, seed=args.seed, progress=step)
    summary = ik_summary(result)
    if args.out:
        write_joint_csv(args.out, result.q_rad)
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        pos, rot = summary["position_error_mm"], summary["orientation_error_rad"]
        t = summary["time_s"]
        print(f"{args.solver} on {trajectory.name}: {trajectory.n_points} points, both arms solved")
        print(f"position error    max {pos['max']:.3e} mm   median {pos['median']:.3e} mm")
        print(f"orientation error max {rot['max']:.3e} rad  median {rot['median']:.3e} rad")
        print(f"solve time        total {t['total']:.3f} s    per point median "
              f"{t['per_point_median'] * 1e3:.3f} ms")
        if args.out:
            print(f"joint angles written to {args.out}")
    return 0


def _solver_list(text: str) -> tuple[str, ...]:
    names = tuple(n.strip() for n in text.split(",") if n.strip())
    for name in names:
        if name not in SOLVERS:
            raise UnknownNameError("solver", name, SOLVERS)
    if not names:
        raise CliError("--solvers needs at least one solver name")
    return names


def _runs(solvers: Sequence[str], seeds: int) -> int:
    return sum(seeds if name in STOCHASTIC_SOLVERS else 1 for name in solvers)


def selection_json(result: SelectionResult) -> dict[str, Any]:
    """JSON form of a selection: Q and ranks per solver, ties, agreement, conditioning."""
    return {
        "trajectory": result.trajectory.name,
        "tie_rtol": result.tie_rtol,
        "candidates": q_table(result),
        "best": {name: [scheme_json(s) for s in sel.best]
                 for name, sel in result.selections.items()},
        "best_agree": result.best_agree,
        "kendall_tau": {f"{a}-{b}": t for (a, b), t in result.kendall_tau.items()},
        "seeds": {name: {"verdict": st.verdict, "stable": st.stable,
                         "best_counts": [{**scheme_json(s), "count": c}
                                         for s, c in st.best_counts.items()]}
                  for name, st in result.seed_studies.items()},
        "singular_candidates": [scheme_json(s) for s in result.singular_candidates],
    }


def selection_text(result: SelectionResult) -> str:
    """Table of candidates with Q and rank per solver, then the verdicts."""
    names = list(result.selections)
    extra: dict[str, list[str]] = {}
    for name in names:
        scores = [result.selections[name].score_of(s) for s in result.candidates]
        extra[f"Q {name}"] = [f"{sc.q_index:.4e}" for sc in scores]
        extra[f"rank {name}"] = [f"{sc.rank}{'=' if sc.tied_with else ''}" for sc in scores]
    checks = {c.scheme: c for c in result.path_checks}
    extra["conditioning"] = [f"{checks[s].worst_conditioning:.2e}" for s in result.candidates]
    lines = [f"Trajectory {result.trajectory.name}: Q [rad^2/s^4] per candidate "
             f"(= marks a tie within rtol {result.tie_rtol:g})", "",
             scheme_table(result.candidates, extra), ""]
    for name in names:
        lines.append(f"best under {name}: {best_labels(result.selections[name])}")
    lines.append(f"solvers agree on a best scheme: {'yes' if result.best_agree else 'no'}")
    for (a, b), tau in result.kendall_tau.items():
        lines.append(f"Kendall tau {a} vs {b}: {tau:.3f}")
    lines += [st.verdict for st in result.seed_studies.values()]
    lines.append(f"candidates singular on the path: {len(result.singular_candidates)}")
    return "\n".join(lines)


def _pso_options(args: argparse.Namespace) -> dict[str, dict[str, Any]]:
    pso: dict[str, Any] = {}
    if args.pso_particles is not None:
        pso["n_particles"] = args.pso_particles
    if args.pso_iterations is not None:
        pso["iterations"] = args.pso_iterations
    if args.pso_tolerance_mm is not None:
        pso["position_tol_mm"] = args.pso_tolerance_mm
    return {"pso": pso} if pso else {}


def _cmd_select(args: argparse.Namespace) -> int:
    robot = DualArmRobot()
    trajectory = get_trajectory(args.trajectory)
    solvers = _solver_list(args.solvers)
    seeds = tuple(range(args.seed, args.seed + args.seeds))
    total = _runs(solvers, args.seeds) * trajectory.n_points
    with progress_bar(total, f"select {trajectory.name}") as step:
        result = select_scheme(robot, trajectory, solvers, seeds=seeds,
                               solver_options=_pso_options(args), workers=args.workers,
                               progress=step)
    print(json.dumps(selection_json(result), indent=2) if args.json else selection_text(result))
    return 0


def _cmd_paper(args: argparse.Namespace) -> int:
    solvers = ("pso", "ipopt")
    seeds = tuple(range(args.seed, args.seed + args.seeds))
    total = len(PAPER_TRAJECTORIES) * _runs(solvers, args.seeds) * PAPER_POINTS
    with progress_bar(total, "paper study") as step:
        study = run_paper_study(args.out, solvers=solvers, seeds=seeds,
                                solver_options=_pso_options(args), workers=args.workers,
                                progress=step)
    print(f"rank-6 passive sets {study.enumeration.rank6_count} (paper 158), balanced "
          f"{len(study.enumeration.balanced)} (paper 58), candidates "
          f"{len(study.enumeration.candidates)} (paper 26)")
    for traj, result in study.selections.items():
        for name, selection in result.selections.items():
            print(f"{traj} {name:>5}: best {best_labels(selection)}")
    print(f"{len(study.files)} files written to {study.out_dir} in {study.run_time_s:.1f} s; "
          f"see {study.out_dir / 'report.md'}")
    return 0


def _pso_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--seeds", type=_positive_int, default=3,
                        help="number of PSO seeds (default 3)")
    parser.add_argument("--seed", type=_non_negative_int, default=0, help="first seed (default 0)")
    parser.add_argument("--pso-particles", type=_positive_int,
                        help="PSO swarm size (default 500, the paper's)")
    parser.add_argument("--pso-iterations", type=_positive_int,
                        help="PSO iteration cap (default 100)")
    parser.add_argument("--pso-tolerance-mm", type=_positive_float,
                        help="PSO acceptance tolerance on the position error [mm] (default 1)")
    parser.add_argument("--workers", type=_positive_int, default=DEFAULT_WORKERS,
                        help="processes for the trajectory solves; results do not depend on "
                             f"it (default {DEFAULT_WORKERS})")


def _positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not (np.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be finite and > 0, got {text}")
    return value


def _positive_int(text: str) -> int:
    value = _non_negative_int(text)
    if value == 0:
        raise argparse.ArgumentTypeError("must be >= 1")
    return value


def _non_negative_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {value}")
    return value


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line on stderr, exit code 2."""

    def error(self, message: str) -> NoReturn:
        """Print ``prog: error: message`` and exit with code 2."""
        self.exit(2, f"{self.prog}: error: {message}\n")


def _trajectory_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--trajectory", default="z0",
        help="z0, z1000, or a file: CSV x,y,z[,rx,ry,rz] or JSON {\"points\": ...} (default z0)",
    )


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``dualarm-opt``."""
    parser = _Parser(
        prog=PROG, description="Actuator input scheme selection for a dual-arm robot."
    )
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    schemes = sub.add_parser("schemes", help="enumerate valid input schemes (screw theory)")
    schemes.add_argument(
        "--configuration", default="paper-initial",
        help="paper-initial or a JSON file {\"q\": [14 angles, rad]} (default: paper-initial)",
    )
    schemes.add_argument("--min-score", type=_non_negative_int, default=DEFAULT_MIN_SCORE,
                         help=f"candidate score threshold (default {DEFAULT_MIN_SCORE})")
    schemes.add_argument("--per-arm", type=_non_negative_int, default=DEFAULT_PER_ARM,
                         help=f"actuators per arm of a balanced scheme (default {DEFAULT_PER_ARM})")
    schemes.add_argument("--json", action="store_true", help="print one JSON object")
    schemes.set_defaults(func=_cmd_schemes)

    ik = sub.add_parser("ik", help="inverse kinematics along a trajectory")
    _trajectory_argument(ik)
    ik.add_argument("--solver", default="ipopt", choices=sorted(SOLVERS),
                    help="IK solver (default ipopt)")
    ik.add_argument("--seed", type=_non_negative_int, default=0, help="random seed (pso)")
    ik.add_argument("--json", action="store_true", help="print the summary as JSON")
    ik.add_argument("--out", metavar="FILE.csv", help="write the n x 14 joint angles [rad]")
    ik.set_defaults(func=_cmd_ik)

    select = sub.add_parser("select", help="rank the candidate schemes along a trajectory")
    _trajectory_argument(select)
    select.add_argument("--solvers", default="pso,ipopt",
                        help="comma-separated solvers (default pso,ipopt)")
    _pso_arguments(select)
    select.add_argument("--json", action="store_true", help="print one JSON object")
    select.set_defaults(func=_cmd_select)

    paper = sub.add_parser("paper", help="reproduce the paper's whole study")
    paper.add_argument("--out", default="paper-results", metavar="DIR",
                       help="output folder (default paper-results)")
    _pso_arguments(paper)
    paper.set_defaults(func=_cmd_paper)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; return the exit code (0 success, 1 failure, 2 bad input)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args))
    except IKFailedError as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 1
    except DualArmOptError as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
