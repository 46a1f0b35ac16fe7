"""The options several commands share, and the parser every command's options form.

The mechanism, the trajectory and its duration, the solver, the payload and
motors, the PSO's settings and the workers, the outputs and ``--top``; each
command's parser (:class:`CommandParser`) starts its help with its summary
and ends its errors in one line.
"""

from __future__ import annotations

import argparse
import os
from typing import Any, NoReturn

from dualarm_opt.arguments.types import (
    NEGATIVE_NUMBERS,
    bounded,
    duration,
    finite,
    int_in,
    payload_mass,
)
from dualarm_opt.checks import MAX_SEEDS
from dualarm_opt.mechanism.builtins import BUILTIN_MECHANISMS
from dualarm_opt.mechanism.inertia import MAX_INERTIA_KG_M2, MAX_MASS_KG
from dualarm_opt.physics.statics import MAX_PAYLOAD_KG
from dualarm_opt.solvers import SOLVERS
from dualarm_opt.trajectory import (
    MAX_COORDINATE_MM,
    MAX_DURATION_S,
    MAX_POINTS,
    MIN_TIME_STEP_S,
    NAMED_TRAJECTORIES,
)

#: Default worker processes: the machine's cores, at most 2 (2 solvers x seeds per trajectory).
DEFAULT_WORKERS = max(1, min(2, os.cpu_count() or 1))


def pso_arguments(parser: argparse.ArgumentParser) -> None:
    """``--seeds``, ``--seed``, the PSO's settings and ``--workers``."""
    parser.add_argument("--seeds", type=int_in(1, MAX_SEEDS), default=3,
                        help=f"number of PSO seeds, 1 to {MAX_SEEDS} (default 3)")
    parser.add_argument("--seed", type=int_in(0), default=0, help="first seed (default 0)")
    parser.add_argument("--pso-particles", type=int_in(2),
                        help="PSO swarm size (default 500, the paper's)")
    parser.add_argument("--pso-iterations", type=int_in(1),
                        help="PSO iteration cap (default 100)")
    parser.add_argument("--pso-tolerance-mm", type=finite(),
                        help="PSO acceptance tolerance on the position error [mm] (default 1)")
    parser.add_argument("--workers", type=int_in(1), default=DEFAULT_WORKERS,
                        help="processes for the trajectory solves; results do not depend on "
                             f"it (default {DEFAULT_WORKERS})")


def payload_arguments(parser: argparse.ArgumentParser, required: bool,
                      dynamics: bool = False) -> None:
    """``--payload-kg`` and ``--payload-com-mm``; with ``dynamics`` its inertia and the motors."""
    # A private attribute, set per parser: argparse (3.11-3.13) reads it to tell negative
    # values from options; without it "-1,1,1" is taken for an option.
    parser._negative_number_matcher = NEGATIVE_NUMBERS
    parser.add_argument("--payload-kg", type=payload_mass, required=required,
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
    parser.add_argument("--motor-mass-kg", type=bounded(MAX_MASS_KG, "kg"), metavar="M",
                        help="a motor of M kg at every actuated joint, carried by the joint's "
                             f"parent link, M from 0 to {MAX_MASS_KG:g} (1,000 t, as a "
                             "payload) (dynamic criteria; default 0)")
    parser.add_argument("--rotor-inertia-kg-m2", type=bounded(MAX_INERTIA_KG_M2, "kg m^2"),
                        metavar="J",
                        help="reflected rotor inertia of every revolute actuator [kg m^2], J "
                             f"from 0 to {MAX_INERTIA_KG_M2:g} (dynamic criteria; default 0)")


class CommandParser(argparse.ArgumentParser):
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


def trajectory_arguments(parser: argparse.ArgumentParser) -> None:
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
        "--duration-s", type=duration, metavar="D",
        help="retime the trajectory over D seconds with a quintic time law along its arc "
             "length, at rest at both ends (default: its t_s times, else 100 mm/s); D from "
             f"{MIN_TIME_STEP_S:g} to {MAX_DURATION_S:g} s (about 3.2 years), every time "
             f"step at least {MIN_TIME_STEP_S:g} s (the time resolution)",
    )


def mechanism_argument(parser: argparse.ArgumentParser) -> None:
    """``--mechanism``: a built-in's name or a mechanism file."""
    parser.add_argument(
        "--mechanism", default="paper",
        help=f"a built-in mechanism ({', '.join(BUILTIN_MECHANISMS)}), a mechanism file "
             "FILE.toml, or (schemes, home) a robot folder DIR with robot.urdf and robot.yaml "
             "(default paper)",
    )


def solver_argument(parser: argparse.ArgumentParser) -> None:
    """``--solver``: a registered IK solver."""
    parser.add_argument("--solver", default="exact", choices=sorted(SOLVERS), help="IK solver "
                        "(default exact; ipopt: IPOPT on every point, see the docs' Solvers)")


def output_arguments(parser: argparse.ArgumentParser, metavar: str, out_help: str,
                     json_help: str = "print the summary as JSON") -> None:
    """``--json``, ``--out FILE`` and ``--force`` (overwrite ``--out``)."""
    parser.add_argument("--json", action="store_true", help=json_help)
    parser.add_argument("--out", metavar=metavar, help=out_help)
    parser.add_argument("--force", action="store_true", help="overwrite an existing --out file")


def top_argument(parser: argparse.ArgumentParser | argparse._MutuallyExclusiveGroup,
                 text: str) -> None:
    """``--top N``: a shorter table (the text says which rows it keeps)."""
    parser.add_argument("--top", type=int_in(1), metavar="N", help=text)


def command(sub: Any, name: str, summary: str, example: str) -> CommandParser:
    """The parser of the command ``name`` in ``sub``: its summary, and an example in its help."""
    parser: CommandParser = sub.add_parser(name, help=summary, summary=summary,
                                           epilog=f"example:\n  {example}")
    return parser
