"""The commands that run a whole study into a folder: sweep, design and paper."""

from __future__ import annotations

from typing import Any

from dualarm_opt.arguments.options import command, pso_arguments
from dualarm_opt.arguments.types import int_in


def add_sweep(sub: Any) -> None:
    """The ``sweep`` command and its arguments."""
    sweep = command(sub, "sweep", "Run a design sweep (a TOML spec) on Dask: a local cluster, "
                    "or any cluster by address; resumable.",
                    "dualarm-opt sweep design.toml --out sweep-results --workers 2")
    sweep.add_argument("spec", metavar="SPEC.toml", help="the sweep specification")
    sweep.add_argument("--out", required=True, metavar="DIR", help="output folder")
    sweep.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                       help="a running Dask scheduler (default: start a local cluster)")
    sweep.add_argument("--workers", type=int_in(1),
                       help="worker processes of the local cluster (default: the cores)")
    sweep.add_argument("--resume", action="store_true",
                       help="skip the tasks whose results DIR already holds")


#: Most ``design --grid`` points per axis: the square root of
#: :data:`dualarm_opt.design.grid.MAX_GRID_POINTS` (kept here so that the parser
#: does not import the design modules; a test checks that the two agree).
MAX_GRID_PER_AXIS = 50


def add_design(sub: Any) -> None:
    """The ``design`` command and its arguments."""
    design = command(sub, "design", "Optimise a mechanism's dimensions and joint paths in one "
                     "NLP (a TOML spec), optionally against a grid of fixed designs.",
                     "dualarm-opt design design.toml --out design-results --grid 11")
    design.add_argument("spec", metavar="SPEC.toml", help="the design specification")
    design.add_argument("--out", required=True, metavar="DIR",
                        help="output folder, replaced as a whole at the end")
    design.add_argument("--workers", type=int_in(1),
                        help="worker processes of the local Dask cluster (default: the cores)")
    design.add_argument("--grid", type=int_in(2, MAX_GRID_PER_AXIS), metavar="N",
                        help="also solve the fixed-design NLP on an N x N grid of the first "
                             "two parameters (the others at the optimum); N from 2 to "
                             f"{MAX_GRID_PER_AXIS}: a point takes 2 to 7 s")


def add_paper(sub: Any) -> None:
    """The ``paper`` command and its arguments."""
    paper = command(sub, "paper", "Reproduce the paper's whole study: tables, figures and a "
                    "report.", "dualarm-opt paper --out paper-results --seeds 3")
    paper.add_argument("--out", default="paper-results", metavar="DIR",
                       help="output folder, replaced as a whole at the end (default "
                            "paper-results)")
    pso_arguments(paper)
