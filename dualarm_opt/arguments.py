"""The command line's arguments: the parser of ``dualarm-opt`` and the values of its options.

Every option value is checked here, before any work: a bad one ends with
one line on stderr and exit code 2 (argparse's own errors, or
:class:`.CliError`).
"""

from __future__ import annotations

import argparse
import os
import re
from collections.abc import Callable
from typing import Any, NoReturn

import numpy as np

from dualarm_opt import __version__
from dualarm_opt.checks import MAX_SEEDS, positive_float
from dualarm_opt.exceptions import DualArmOptError, InvalidParameterError
from dualarm_opt.interrupts import PROG
from dualarm_opt.mechanism.builtins import BUILTIN_MECHANISMS
from dualarm_opt.mechanism.inertia import MAX_INERTIA_KG_M2, MAX_MASS_KG
from dualarm_opt.physics.dynamics import Motors
from dualarm_opt.physics.statics import MAX_PAYLOAD_KG, Payload
from dualarm_opt.report.dynamics import MAX_REPORTED_SCHEMES
from dualarm_opt.report.schemes import LISTED_SCHEMES
from dualarm_opt.selection import CRITERIA
from dualarm_opt.solvers import SOLVERS
from dualarm_opt.solvers.solve_rate import MAX_TARGETS
from dualarm_opt.trajectory import (
    MAX_COORDINATE_MM,
    MAX_DURATION_S,
    MAX_POINTS,
    MIN_TIME_STEP_S,
    NAMED_TRAJECTORIES,
    check_duration,
)

#: Default worker processes: the machine's cores, at most 2 (2 solvers x seeds per trajectory).
DEFAULT_WORKERS = max(1, min(2, os.cpu_count() or 1))


class CliError(DualArmOptError):
    """A command-line argument is invalid."""


def name_list(text: str, option: str) -> tuple[str, ...]:
    """The comma-separated names of ``option``, at least one."""
    names = tuple(n.strip() for n in text.split(",") if n.strip())
    if not names:
        raise CliError(f"{option} needs at least one name")
    return names


def _numbers(text: str, option: str, count: int | None = None) -> list[float]:
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        raise CliError(f"{option} needs comma-separated numbers, got {text!r}") from None
    if count is not None and len(values) != count:
        raise CliError(f"{option} needs {count} comma-separated numbers, got {text!r}")
    if not all(np.isfinite(values)):
        raise CliError(f"{option} needs finite numbers, got {text!r}")
    return values


def _split(text: str) -> int | tuple[int, ...]:
    """An argparse type: ``4`` (every limb) or ``4,3`` (one count per limb)."""
    try:
        counts = tuple(int(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"needs a count or comma-separated counts per limb, "
                                         f"got {text!r}") from None
    if min(counts) < 0:
        raise argparse.ArgumentTypeError(f"counts must be >= 0, got {text}")
    return counts[0] if len(counts) == 1 else counts


def payload_of(args: argparse.Namespace) -> Payload | None:
    """The payload of ``--payload-kg`` and ``--payload-com-mm``, or None without a mass."""
    if args.payload_kg is None:
        for option in ("payload_com_mm", "payload_inertia_kg_m2"):
            if getattr(args, option, None) is not None:
                raise CliError(f"--{option.replace('_', '-')} needs --payload-kg")
        return None
    x, y, z = (_numbers(args.payload_com_mm, "--payload-com-mm", 3) if args.payload_com_mm
               else (0.0, 0.0, 0.0))
    text = getattr(args, "payload_inertia_kg_m2", None)
    inertia = None if text is None else _inertia(text, "--payload-inertia-kg-m2")
    if inertia is not None and args.payload_kg == 0 and np.any(inertia):
        raise CliError("--payload-inertia-kg-m2 needs a mass: with --payload-kg 0 there is no "
                       "body to turn (a body without mass has no rotational inertia)")
    try:
        if inertia is None:
            return Payload(mass_kg=args.payload_kg, com_mm=(x, y, z))
        return Payload(mass_kg=args.payload_kg, com_mm=(x, y, z), inertia_kg_m2=inertia)
    except InvalidParameterError as exc:
        option = "--payload-inertia-kg-m2" if "inertia" in str(exc) else "--payload-com-mm"
        raise CliError(f"{option}: {exc}") from None


def _inertia(text: str, option: str) -> tuple[tuple[float, ...], ...]:
    """``IXX,IYY,IZZ[,IXY,IXZ,IYZ]`` [kg m^2] as a symmetric 3 x 3 tensor."""
    values = _numbers(text, option)
    if len(values) not in (3, 6):
        raise CliError(f"{option} needs IXX,IYY,IZZ or IXX,IYY,IZZ,IXY,IXZ,IYZ, got {text!r}")
    ixx, iyy, izz, ixy, ixz, iyz = (*values, 0.0, 0.0, 0.0)[:6]
    return ((ixx, ixy, ixz), (ixy, iyy, iyz), (ixz, iyz, izz))


def motors_of(args: argparse.Namespace) -> Motors | None:
    """The motors of ``--motor-mass-kg`` and ``--rotor-inertia-kg-m2``, or None without them."""
    if args.motor_mass_kg is None and args.rotor_inertia_kg_m2 is None:
        return None
    return Motors(mass_kg=args.motor_mass_kg or 0.0,
                  rotor_inertia_kg_m2=args.rotor_inertia_kg_m2 or 0.0)


def weights_of(text: str) -> dict[str, float]:
    """``name=weight,name=weight`` as a mapping."""
    weights: dict[str, float] = {}
    for item in (i.strip() for i in text.split(",") if i.strip()):
        name, sep, value = item.partition("=")
        if not sep:
            raise CliError(f"--weights needs NAME=WEIGHT items, got {item!r}")
        weights[name.strip()] = _numbers(value, f"--weights {name.strip()}", 1)[0]
    return weights


def pso_options(args: argparse.Namespace) -> dict[str, dict[str, Any]]:
    """The PSO settings given on the command line, as ``solver_options`` (empty: defaults)."""
    pso: dict[str, Any] = {}
    if args.pso_particles is not None:
        pso["n_particles"] = args.pso_particles
    if args.pso_iterations is not None:
        pso["iterations"] = args.pso_iterations
    if args.pso_tolerance_mm is not None:
        pso["position_tol_mm"] = args.pso_tolerance_mm
    return {"pso": pso} if pso else {}


def _int_in(minimum: int, maximum: int | None = None) -> Callable[[str], int]:
    """An argparse type: an integer within [minimum, maximum], with a message saying so."""
    bound = f">= {minimum}" if maximum is None else f"between {minimum} and {maximum}"

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
        if value < minimum or (maximum is not None and value > maximum):
            raise argparse.ArgumentTypeError(f"must be {bound}, got {value}")
        return value

    return parse


def _finite(allow_zero: bool = False) -> Callable[[str], float]:
    """An argparse type: a finite number > 0, or >= 0 with ``allow_zero``."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
        try:
            return positive_float("the value", value, allow_zero=allow_zero)
        except InvalidParameterError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    return parse


def _pso_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--seeds", type=_int_in(1, MAX_SEEDS), default=3,
                        help=f"number of PSO seeds, 1 to {MAX_SEEDS} (default 3)")
    parser.add_argument("--seed", type=_int_in(0), default=0, help="first seed (default 0)")
    parser.add_argument("--pso-particles", type=_int_in(2),
                        help="PSO swarm size (default 500, the paper's)")
    parser.add_argument("--pso-iterations", type=_int_in(1),
                        help="PSO iteration cap (default 100)")
    parser.add_argument("--pso-tolerance-mm", type=_finite(),
                        help="PSO acceptance tolerance on the position error [mm] (default 1)")
    parser.add_argument("--workers", type=_int_in(1), default=DEFAULT_WORKERS,
                        help="processes for the trajectory solves; results do not depend on "
                             f"it (default {DEFAULT_WORKERS})")


def _payload_mass(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not 0 <= value <= MAX_PAYLOAD_KG:
        raise argparse.ArgumentTypeError(f"must be a mass from 0 to {MAX_PAYLOAD_KG:g} kg, "
                                         f"got {text}")
    return value


def _bounded(maximum: float, unit: str) -> Callable[[str], float]:
    """An argparse type: a finite number from 0 to ``maximum`` [``unit``]."""

    def parse(text: str) -> float:
        value = _finite(allow_zero=True)(text)
        if value > maximum:
            raise argparse.ArgumentTypeError(f"must be at most {maximum:g} {unit}, got {text}: "
                                             "a unit mistake?")
        return value

    return parse


_UNSIGNED = r"(?:\d+\.?\d*(?:e[-+]?\d+)?|\.\d+(?:e[-+]?\d+)?|inf(?:inity)?|nan)"
#: What argparse takes for a negative number, not an option: ``-2``, ``-1e-3`` and the
#: comma-separated lists of ``--payload-com-mm -10,0,5`` and ``--payload-inertia-kg-m2
#: -1,1,1`` (argparse's own pattern knows only ``-2`` and ``-.5``; the options of these
#: parsers never look like numbers).
NEGATIVE_NUMBERS = re.compile(rf"^-{_UNSIGNED}(?:,[-+]?{_UNSIGNED})*$", re.IGNORECASE)


def _payload_arguments(parser: argparse.ArgumentParser, required: bool,
                       dynamics: bool = False) -> None:
    # A private attribute, set per parser: argparse (3.11-3.13) reads it to tell negative
    # values from options; without it "-1,1,1" is taken for an option.
    parser._negative_number_matcher = NEGATIVE_NUMBERS
    parser.add_argument("--payload-kg", type=_payload_mass, required=required,
                        help="mass the platform carries [kg], from 0 to "
                             f"{MAX_PAYLOAD_KG:g} (1,000 t); its weight acts along -Z")
    parser.add_argument("--payload-com-mm", metavar="X,Y,Z",
                        help="its centre of mass in the platform frame [mm], each within 1e6 "
                             "(1 km) (default 0,0,0)")
    if not dynamics:
        return
    parser.add_argument("--payload-inertia-kg-m2", metavar="IXX,IYY,IZZ[,IXY,IXZ,IYZ]",
                        help="its inertia about its centre of mass, platform axes [kg m^2]: a "
                             "rigid body's (positive semi-definite, the triangle inequalities), "
                             f"entries at most {MAX_INERTIA_KG_M2:g}, and a mass with it "
                             "(default 0: a point mass; the dynamic criteria use it)")
    parser.add_argument("--motor-mass-kg", type=_bounded(MAX_MASS_KG, "kg"), metavar="M",
                        help="a motor of M kg at every actuated joint, carried by the joint's "
                             f"parent link, M from 0 to {MAX_MASS_KG:g} (1,000 t, as a "
                             "payload) (dynamic criteria; default 0)")
    parser.add_argument("--rotor-inertia-kg-m2", type=_bounded(MAX_INERTIA_KG_M2, "kg m^2"),
                        metavar="J",
                        help="reflected rotor inertia of every revolute actuator [kg m^2], J "
                             f"from 0 to {MAX_INERTIA_KG_M2:g} (dynamic criteria; default 0)")


class _Parser(argparse.ArgumentParser):
    """An argument parser whose help starts with its summary and whose errors are one line."""

    def __init__(self, *args: Any, summary: str = "", **kwargs: Any) -> None:
        kwargs.setdefault("formatter_class", argparse.RawDescriptionHelpFormatter)
        super().__init__(*args, **kwargs)
        self.summary = summary

    def format_help(self) -> str:
        """The one-sentence summary, then argparse's usage, options and example."""
        text = super().format_help()
        return f"{self.summary}\n\n{text}" if self.summary else text

    def error(self, message: str) -> NoReturn:
        """Print ``prog: error: message`` and exit with code 2."""
        self.exit(2, f"{self.prog}: error: {message}\n")


def _duration(text: str) -> float:
    """An argparse type: a duration [s] in the range of :func:`.check_duration`."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    try:
        return check_duration("the value", value)
    except InvalidParameterError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _trajectory_arguments(parser: argparse.ArgumentParser) -> None:
    """``--trajectory`` and ``--duration-s``."""
    parser.add_argument(
        "--trajectory",
        help=f"{', '.join(NAMED_TRAJECTORIES)}, or a file: CSV with the columns x,y,z "
             "[mm], optional rx,ry,rz [rad] and t_s [s], named in its header in any order, or "
             "JSON {\"points\": ..., \"t_s\": ...}; at most "
             f"{MAX_POINTS:,} points, coordinates within +-{MAX_COORDINATE_MM:g} mm (1 km) "
             "(default: the mechanism's)",
    )
    parser.add_argument(
        "--duration-s", type=_duration, metavar="D",
        help="retime the trajectory over D seconds with a quintic time law along its arc "
             "length, at rest at both ends (default: its t_s times, else 100 mm/s); D from "
             f"{MIN_TIME_STEP_S:g} to {MAX_DURATION_S:g} s (about 3.2 years), every time "
             f"step at least {MIN_TIME_STEP_S:g} s (the time resolution)",
    )


def _mechanism_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--mechanism", default="paper",
        help=f"a built-in mechanism ({', '.join(BUILTIN_MECHANISMS)}) or a mechanism file "
             "FILE.toml (default paper)",
    )


def _solver_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--solver", default="exact", choices=sorted(SOLVERS), help="IK solver "
                        "(default exact; ipopt: IPOPT on every point, see the docs' Solvers)")


def _output_arguments(parser: argparse.ArgumentParser, metavar: str, out_help: str,
                      json_help: str = "print the summary as JSON") -> None:
    """``--json``, ``--out FILE`` and ``--force`` (overwrite ``--out``)."""
    parser.add_argument("--json", action="store_true", help=json_help)
    parser.add_argument("--out", metavar=metavar, help=out_help)
    parser.add_argument("--force", action="store_true", help="overwrite an existing --out file")


def _top_argument(parser: argparse.ArgumentParser | argparse._MutuallyExclusiveGroup,
                  text: str) -> None:
    """``--top N``: a shorter table (the text says which rows it keeps)."""
    parser.add_argument("--top", type=_int_in(1), metavar="N", help=text)


def _command(sub: Any, name: str, summary: str, example: str) -> _Parser:
    parser: _Parser = sub.add_parser(name, help=summary, summary=summary,
                                     epilog=f"example:\n  {example}")
    return parser


def _add_schemes(sub: Any) -> None:
    """The ``schemes`` command and its arguments."""
    schemes = _command(sub, "schemes", "List the valid actuation schemes of a mechanism at a "
                       "configuration (screw theory).", "dualarm-opt schemes --min-score 46 --json")
    _mechanism_argument(schemes)
    schemes.add_argument(
        "--configuration",
        help="a named configuration of the mechanism (home, or one of its own) or a JSON file "
             "{\"q\": [angles, rad]} or {\"limbs\": {NAME: [...]}} (default: the mechanism's "
             "reference configuration, home unless it names another)",
    )
    schemes.add_argument("--min-score", type=_int_in(0),
                         help="candidate score threshold (default: the mechanism's, 44 for the "
                              "paper)")
    schemes.add_argument("--per-limb", type=_split, metavar="N[,N...]",
                         help="actuators per limb of a balanced scheme: one count for every "
                              "limb, or one per limb summing to the mobility (4,3) (default: "
                              "the mechanism's, 4 for the paper)")
    listed = schemes.add_mutually_exclusive_group()
    listed.add_argument("--all", action="store_true",
                        help="list every balanced scheme, in Table 2 order (default: the first "
                             f"{LISTED_SCHEMES} in that order)")
    _top_argument(listed, "list only the N best balanced schemes, best first: by score (the "
                          "closer its joints are to the base, the higher), ties in Table 2 "
                          f"order (default: the first {LISTED_SCHEMES} in Table 2 order, "
                          "lowest score first; --json always gives every one)")
    schemes.add_argument("--json", action="store_true", help="print one JSON object")


def _add_ik(sub: Any) -> None:
    """The ``ik`` command and its arguments."""
    ik = _command(sub, "ik", "Solve the inverse kinematics of every limb along a trajectory.",
                  "dualarm-opt ik --trajectory z1000 --solver ipopt --out q.csv --errors")
    _mechanism_argument(ik)
    _trajectory_arguments(ik)
    _solver_argument(ik)
    ik.add_argument("--seed", type=_int_in(0), default=0, help="random seed (pso)")
    _output_arguments(ik, "FILE.csv", "write every joint's value per point [rad] or [mm]")
    ik.add_argument("--errors", action="store_true",
                    help="add each point's pose errors and closure gap to --out")


def _add_dynamics(sub: Any) -> None:
    """The ``dynamics`` command and its arguments."""
    dynamics = _command(sub, "dynamics", "Actuator forces, speeds, power and energy of the "
                        "candidate schemes (or one) along a trajectory, with the links' masses, "
                        "a payload and motors.",
                        "dualarm-opt dynamics --payload-kg 50 --motor-mass-kg 3 "
                        "--scheme \"1 2 3 4 9 10 11 14\" --out tau.csv --plot tau.png")
    _mechanism_argument(dynamics)
    _trajectory_arguments(dynamics)
    _solver_argument(dynamics)
    dynamics.add_argument("--scheme", metavar="\"J1 J2 ...\"",
                          help="one scheme by its actuated joints, 1-based; refused if it is "
                               "singular at a point of the path (default: every candidate, "
                               f"at most {MAX_REPORTED_SCHEMES:,}; more are refused: rank them "
                               "with select --criteria dyn_peak_torque)")
    _payload_arguments(dynamics, required=False, dynamics=True)
    _output_arguments(dynamics, "FILE.csv", "one scheme's path: t_s, every joint's q, qd, qdd "
                      "and each actuator's tau<j>", json_help="print one JSON object")
    dynamics.add_argument("--plot", metavar="FILE.png",
                          help="one scheme's actuator force against speed, peak and RMS marked")


def _add_solve_rate(sub: Any) -> None:
    """The ``solve-rate`` command and its arguments."""
    rate = _command(sub, "solve-rate", "Measure a solver's cold-start solve rate on random "
                    "reachable targets of one limb.",
                    "dualarm-opt solve-rate --mechanism dual-panda --n 1000 --json")
    _mechanism_argument(rate)
    rate.add_argument("--limb", help="the limb's name (default: the first limb)")
    _solver_argument(rate)
    rate.add_argument("--n", type=_int_in(1, MAX_TARGETS), default=10_000,
                      help=f"number of random targets (default 10000, at most {MAX_TARGETS:,})")
    rate.add_argument("--seed", type=_int_in(0), default=0, help="seed of the targets")
    rate.add_argument("--budget-ms", type=_finite(), default=50.0,
                      help="cold-start time budget per target of exact, ipopt [ms] (default 50)")
    _output_arguments(rate, "FILE.csv", "write one row per target")


def _add_select(sub: Any) -> None:
    """The ``select`` command and its arguments."""
    select = _command(sub, "select", "Rank the candidate schemes by Q along a trajectory, "
                      "under each solver.", "dualarm-opt select --trajectory z1000 "
                      "--solvers pso,ipopt --seeds 3")
    _mechanism_argument(select)
    _trajectory_arguments(select)
    select.add_argument("--solvers", default="pso,ipopt",
                        help="comma-separated solvers (default pso,ipopt)")
    _pso_arguments(select)
    select.add_argument("--criteria", default="q_paper",
                        help=f"comma-separated criteria, in lexicographic order: "
                             f"{', '.join(CRITERIA)} (default q_paper)")
    _payload_arguments(select, required=False, dynamics=True)
    select.add_argument("--weights", metavar="NAME=W,...",
                        help="recommend by the weighted sum of the criteria normalised to [0, 1] "
                             "instead of their lexicographic order")
    _top_argument(select, "list only the N best candidates, best first: by Q under the first "
                          "solver, and with --criteria by the recommendation's rule (default: "
                          "every candidate; --json always gives every one)")
    select.add_argument("--json", action="store_true", help="print one JSON object")


def _add_statics(sub: Any) -> None:
    """The ``statics`` command and its arguments."""
    statics = _command(sub, "statics", "Actuator loads, singularity margin and transmission of "
                       "the candidate schemes (those select compares) at one configuration "
                       "under a payload.",
                       "dualarm-opt statics --payload-kg 50 --json")
    _mechanism_argument(statics)
    statics.add_argument(
        "--configuration",
        help="a named configuration or a JSON file {\"q\": [...]} that closes the loop "
             "(default: home if it closes the loop, else the solved start of the mechanism's "
             "trajectory)")
    _payload_arguments(statics, required=True)
    _top_argument(statics, "list only the N schemes with the smallest peak load (default: "
                           "every candidate; --json always gives every one)")
    statics.add_argument("--json", action="store_true", help="print one JSON object")


def _add_home(sub: Any) -> None:
    """The ``home`` command and its arguments."""
    home = _command(sub, "home", "Find a home configuration: every limb reaching its grasp of "
                    "the platform's home pose, far from its joint limits and from singularity.",
                    "dualarm-opt home --mechanism my_robot.toml --out home.json")
    _mechanism_argument(home)
    home.add_argument("--seed", type=_int_in(0), default=0,
                      help="seed of the random starts (default 0)")
    _output_arguments(home, "FILE.json", "write the configuration as {\"q\": [...]}, a file "
                      "the other commands read with --configuration", json_help="print one "
                      "JSON object")


def _add_sweep(sub: Any) -> None:
    """The ``sweep`` command and its arguments."""
    sweep = _command(sub, "sweep", "Run a design sweep (a TOML spec) on Dask: a local cluster, "
                     "or any cluster by address; resumable.",
                     "dualarm-opt sweep design.toml --out sweep-results --workers 2")
    sweep.add_argument("spec", metavar="SPEC.toml", help="the sweep specification")
    sweep.add_argument("--out", required=True, metavar="DIR", help="output folder")
    sweep.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                       help="a running Dask scheduler (default: start a local cluster)")
    sweep.add_argument("--workers", type=_int_in(1),
                       help="worker processes of the local cluster (default: the cores)")
    sweep.add_argument("--resume", action="store_true",
                       help="skip the tasks whose results DIR already holds")


#: Most ``design --grid`` points per axis: the square root of
#: :data:`dualarm_opt.design.grid.MAX_GRID_POINTS` (kept here so that the parser
#: does not import the design modules; a test checks that the two agree).
MAX_GRID_PER_AXIS = 50


def _add_design(sub: Any) -> None:
    """The ``design`` command and its arguments."""
    design = _command(sub, "design", "Optimise a mechanism's dimensions and joint paths in one "
                      "NLP (a TOML spec), optionally against a grid of fixed designs.",
                      "dualarm-opt design design.toml --out design-results --grid 11")
    design.add_argument("spec", metavar="SPEC.toml", help="the design specification")
    design.add_argument("--out", required=True, metavar="DIR",
                        help="output folder, replaced as a whole at the end")
    design.add_argument("--workers", type=_int_in(1),
                        help="worker processes of the local Dask cluster (default: the cores)")
    design.add_argument("--grid", type=_int_in(2, MAX_GRID_PER_AXIS), metavar="N",
                        help="also solve the fixed-design NLP on an N x N grid of the first "
                             "two parameters (the others at the optimum); N from 2 to "
                             f"{MAX_GRID_PER_AXIS}: a point takes 2 to 7 s")


def _add_examples(sub: Any) -> None:
    """The ``examples`` command and its arguments."""
    examples = _command(sub, "examples", "Copy the shipped example files (the built-in "
                        "mechanisms' TOML files and URDFs, a sweep spec, a design spec) into a "
                        "folder.", "dualarm-opt examples examples")
    examples.add_argument("out", metavar="DIR",
                          help="the folder to copy them into (created if needed; other files "
                               "in it are left alone)")
    examples.add_argument("--force", action="store_true",
                          help="replace example files already in DIR")


def _add_cache(sub: Any) -> None:
    """The ``cache`` command and its arguments."""
    cache = _command(sub, "cache", "Show the compiled-code cache (its folder, libraries and "
                     "size), or clear it.", "dualarm-opt cache --clear")
    cache.add_argument("--clear", action="store_true",
                       help="remove every compiled library (the next commands build them "
                            "again, in the background)")
    cache.add_argument("--json", action="store_true", help="print one JSON object")


def _add_paper(sub: Any) -> None:
    """The ``paper`` command and its arguments."""
    paper = _command(sub, "paper", "Reproduce the paper's whole study: tables, figures and a "
                     "report.", "dualarm-opt paper --out paper-results --seeds 3")
    paper.add_argument("--out", default="paper-results", metavar="DIR",
                       help="output folder, replaced as a whole at the end (default "
                            "paper-results)")
    _pso_arguments(paper)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``dualarm-opt``."""
    parser = _Parser(
        prog=PROG,
        summary="Choose which joints of a closed-chain mechanism to actuate (built-ins such as "
                "a published dual-arm robot, or your own from URDF files).",
        epilog="example:\n  dualarm-opt paper --out paper-results",
    )
    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    sub = parser.add_subparsers(dest="command", parser_class=_Parser, title="commands",
                                metavar="COMMAND")
    _add_schemes(sub)
    _add_ik(sub)
    _add_dynamics(sub)
    _add_solve_rate(sub)
    _add_select(sub)
    _add_statics(sub)
    _add_home(sub)
    _add_sweep(sub)
    _add_design(sub)
    _add_examples(sub)
    _add_cache(sub)
    _add_paper(sub)
    return parser
