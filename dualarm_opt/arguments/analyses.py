"""The commands that analyse one mechanism and print what they find.

``schemes``, ``ik``, ``dynamics``, ``solve-rate``, ``select``, ``statics``
and ``home``.
"""

from __future__ import annotations

from typing import Any

from dualarm_opt.arguments.options import (
    command,
    mechanism_argument,
    output_arguments,
    payload_arguments,
    pso_arguments,
    solver_argument,
    top_argument,
    trajectory_arguments,
)
from dualarm_opt.arguments.trees import task_argument, tree_arguments
from dualarm_opt.arguments.types import finite, int_in, split_counts
from dualarm_opt.report.dynamics import MAX_REPORTED_SCHEMES
from dualarm_opt.report.schemes import LISTED_SCHEMES
from dualarm_opt.schemes.validity import MODES
from dualarm_opt.selection import CRITERIA
from dualarm_opt.solvers.solve_rate import MAX_TARGETS


def add_schemes(sub: Any) -> None:
    """The ``schemes`` command and its arguments."""
    schemes = command(sub, "schemes", "List the valid actuation schemes of a mechanism at a "
                      "configuration (screw theory).", "dualarm-opt schemes --min-score 46 --json")
    mechanism_argument(schemes)
    schemes.add_argument(
        "--configuration",
        help="a named configuration of the mechanism (home, or one of its own) or a JSON file "
             "{\"q\": [angles, rad]} or {\"limbs\": {NAME: [...]}} (default: the mechanism's "
             "reference configuration, home unless it names another)",
    )
    schemes.add_argument("--min-score", type=int_in(0),
                         help="candidate score threshold (default: the mechanism's, 44 for the "
                              "paper)")
    schemes.add_argument("--per-limb", type=split_counts, metavar="N[,N...]",
                         help="actuators per limb of a balanced scheme: one count for every "
                              "limb, or one per limb summing to the mobility (4,3) (default: "
                              "the mechanism's, 4 for the paper)")
    listed = schemes.add_mutually_exclusive_group()
    listed.add_argument("--all", action="store_true",
                        help="list every balanced scheme, in Table 2 order (default: the first "
                             f"{LISTED_SCHEMES} in that order)")
    top_argument(listed, "list only the N best balanced schemes, best first: by score (the "
                          "closer its joints are to the base, the higher), ties in Table 2 "
                          f"order (default: the first {LISTED_SCHEMES} in Table 2 order, "
                          "lowest score first; --json always gives every one)")
    tree_arguments(schemes)
    schemes.add_argument("--mode", choices=MODES,
                         help="for a robot folder: all (with the motors locked nothing moves, "
                              "as many as the mobility) or output (the output frame cannot "
                              "move, idle motions allowed) (default: output with an output "
                              "frame, else all)")
    schemes.add_argument("--json", action="store_true", help="print one JSON object")


def add_ik(sub: Any) -> None:
    """The ``ik`` command and its arguments."""
    ik = command(sub, "ik", "Solve the inverse kinematics of every limb along a trajectory.",
                 "dualarm-opt ik --trajectory z1000 --solver ipopt --out q.csv --errors")
    mechanism_argument(ik)
    trajectory_arguments(ik)
    solver_argument(ik)
    ik.add_argument("--seed", type=int_in(0), default=0, help="random seed (pso)")
    output_arguments(ik, "FILE.csv", "write every joint's value per point [rad] or [mm]")
    ik.add_argument("--errors", action="store_true",
                    help="add each point's pose errors and closure gap to --out")
    tree_arguments(ik)
    task_argument(ik)


def add_dynamics(sub: Any) -> None:
    """The ``dynamics`` command and its arguments."""
    dynamics = command(sub, "dynamics", "Actuator forces, speeds, power and energy of the "
                       "candidate schemes (or one) along a trajectory, with the links' masses, "
                       "a payload and motors.",
                       "dualarm-opt dynamics --payload-kg 50 --motor-mass-kg 3 "
                       "--scheme \"1 2 3 4 9 10 11 14\" --out tau.csv --plot tau.png")
    mechanism_argument(dynamics)
    trajectory_arguments(dynamics)
    solver_argument(dynamics)
    dynamics.add_argument("--scheme", metavar="\"J1 J2 ...\"",
                          help="one scheme by its actuated joints, 1-based; refused if it is "
                               "singular at a point of the path (default: every candidate, "
                               f"at most {MAX_REPORTED_SCHEMES:,}; more are refused: rank them "
                               "with select --criteria dyn_peak_torque)")
    payload_arguments(dynamics, required=False, dynamics=True)
    output_arguments(dynamics, "FILE.csv", "one scheme's path: t_s, every joint's q, qd, qdd "
                     "and each actuator's tau<j>", json_help="print one JSON object")
    dynamics.add_argument("--plot", metavar="FILE.png",
                          help="one scheme's actuator force against speed, peak and RMS marked")


def add_solve_rate(sub: Any) -> None:
    """The ``solve-rate`` command and its arguments."""
    rate = command(sub, "solve-rate", "Measure a solver's cold-start solve rate on random "
                   "reachable targets of one limb.",
                   "dualarm-opt solve-rate --mechanism dual-panda --n 1000 --json")
    mechanism_argument(rate)
    rate.add_argument("--limb", help="the limb's name (default: the first limb)")
    solver_argument(rate)
    rate.add_argument("--n", type=int_in(1, MAX_TARGETS), default=10_000,
                      help=f"number of random targets (default 10000, at most {MAX_TARGETS:,})")
    rate.add_argument("--seed", type=int_in(0), default=0, help="seed of the targets")
    rate.add_argument("--budget-ms", type=finite(), default=50.0,
                      help="cold-start time budget per target of exact, ipopt [ms] (default 50)")
    output_arguments(rate, "FILE.csv", "write one row per target")


def add_select(sub: Any) -> None:
    """The ``select`` command and its arguments."""
    select = command(sub, "select", "Rank the candidate schemes by Q along a trajectory, "
                     "under each solver.", "dualarm-opt select --trajectory z1000 "
                     "--solvers pso,ipopt --seeds 3")
    mechanism_argument(select)
    trajectory_arguments(select)
    select.add_argument("--solvers", default="pso,ipopt",
                        help="comma-separated solvers (default pso,ipopt)")
    pso_arguments(select)
    select.add_argument("--criteria", default="q_paper",
                        help=f"comma-separated criteria, in lexicographic order: "
                             f"{', '.join(CRITERIA)} (default q_paper)")
    payload_arguments(select, required=False, dynamics=True)
    select.add_argument("--weights", metavar="NAME=W,...",
                        help="recommend by the weighted sum of the criteria normalised to [0, 1] "
                             "instead of their lexicographic order")
    top_argument(select, "list only the N best candidates, best first: by Q under the first "
                          "solver, and with --criteria by the recommendation's rule (default: "
                          "every candidate; --json always gives every one)")
    tree_arguments(select)
    task_argument(select)
    select.add_argument("--mode", choices=MODES,
                        help="for a tree: the candidates' validity mode (default: output with "
                             "an output frame, else all)")
    select.add_argument("--json", action="store_true", help="print one JSON object")


def add_statics(sub: Any) -> None:
    """The ``statics`` command and its arguments."""
    statics = command(sub, "statics", "Actuator loads, singularity margin and transmission of "
                      "the candidate schemes (those select compares) at one configuration "
                      "under a payload.",
                      "dualarm-opt statics --payload-kg 50 --json")
    mechanism_argument(statics)
    statics.add_argument(
        "--configuration",
        help="a named configuration or a JSON file {\"q\": [...]} that closes the loop "
             "(default: home if it closes the loop, else the solved start of the mechanism's "
             "trajectory)")
    payload_arguments(statics, required=True)
    top_argument(statics, "list only the N schemes with the smallest peak load (default: "
                           "every candidate; --json always gives every one)")
    statics.add_argument("--json", action="store_true", help="print one JSON object")


def add_home(sub: Any) -> None:
    """The ``home`` command and its arguments."""
    home = command(sub, "home", "Find a home configuration: every limb reaching its grasp of "
                   "the platform's home pose, far from its joint limits and from singularity.",
                   "dualarm-opt home --mechanism my_robot.toml --out home.json")
    mechanism_argument(home)
    tree_arguments(home)
    home.add_argument("--seed", type=int_in(0), default=0,
                      help="seed of the random starts (default 0)")
    output_arguments(home, "FILE.json", "write the configuration as {\"q\": [...]}, a file "
                     "the other commands read with --configuration", json_help="print one "
                     "JSON object")
