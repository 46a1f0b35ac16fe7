"""The parser of ``dualarm-opt``: every command of the three families."""

from __future__ import annotations

import argparse

from dualarm_opt import __version__
from dualarm_opt.arguments.analyses import (
    add_dynamics,
    add_home,
    add_ik,
    add_schemes,
    add_select,
    add_solve_rate,
    add_statics,
)
from dualarm_opt.arguments.drawing import add_draw, add_study
from dualarm_opt.arguments.options import CommandParser
from dualarm_opt.arguments.studies import add_design, add_paper, add_sweep
from dualarm_opt.arguments.tools import add_cache, add_examples
from dualarm_opt.arguments.trees import add_fk
from dualarm_opt.interrupts import PROG


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``dualarm-opt``."""
    parser = CommandParser(
        prog=PROG,
        summary="Choose which joints of a closed-chain mechanism to actuate (built-ins such as "
                "a published dual-arm robot, or your own from URDF files).",
        epilog="example:\n  dualarm-opt paper --out paper-results",
    )
    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    sub = parser.add_subparsers(dest="command", parser_class=CommandParser, title="commands",
                                metavar="COMMAND")
    add_schemes(sub)
    add_ik(sub)
    add_fk(sub)
    add_draw(sub)
    add_study(sub)
    add_dynamics(sub)
    add_solve_rate(sub)
    add_select(sub)
    add_statics(sub)
    add_home(sub)
    add_sweep(sub)
    add_design(sub)
    add_examples(sub)
    add_cache(sub)
    add_paper(sub)
    return parser
