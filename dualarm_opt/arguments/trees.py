"""The options of a tree (a robot folder or a tree file), and the ``fk`` command.

``--output-frame``, ``--actuatable``, ``--mode`` and ``--task`` apply to a
tree only; a limbs-and-platform mechanism's own options (``--min-score``,
``--all``) do not apply to one. Both mistakes are one line naming the
option.
"""

from __future__ import annotations

import argparse
from typing import Any

from dualarm_opt.app.tree_run import DEFAULT_TOP, TreeOptions
from dualarm_opt.arguments.options import command, output_arguments
from dualarm_opt.arguments.types import int_in
from dualarm_opt.arguments.values import CliError
from dualarm_opt.schemes import MODES


def tree_arguments(parser: argparse.ArgumentParser) -> None:
    """``--output-frame`` and ``--actuatable``: how a robot folder (URDF + YAML) is read."""
    parser.add_argument("--output-frame", metavar="NAME",
                        help="for a robot folder: the frame the mechanism moves (default: the "
                             "URDF's foot_frame, effector_frame or eff_frame)")
    parser.add_argument("--actuatable", metavar="PATTERN[,PATTERN...]",
                        type=lambda text: tuple(p for p in text.split(",") if p),
                        help="for a robot folder: the joints a motor may go on, names or "
                             "regular expressions searched in the joint names (default: all)")


def tree_options(args: argparse.Namespace) -> TreeOptions:
    """The options of a robot folder; those of a limbs-and-platform mechanism do not apply."""
    for option in ("min_score", "all"):
        if getattr(args, option, None):
            raise CliError(f"--{option.replace('_', '-')} applies to a limbs-and-platform "
                           "mechanism, not to a robot folder")
    return TreeOptions(output_frame=args.output_frame, actuatable=args.actuatable,
                       configuration=getattr(args, "configuration", None),
                       mode=getattr(args, "mode", None), top=getattr(args, "top", None)
                       or DEFAULT_TOP, per_group=getattr(args, "per_limb", None),
                       seed=getattr(args, "seed", 0))


def check_limb_options(args: argparse.Namespace) -> None:
    """The options of a robot folder are refused on a limbs-and-platform mechanism."""
    for option in ("output_frame", "actuatable", "mode", "task"):
        if getattr(args, option, None) is not None:
            raise CliError(f"--{option.replace('_', '-')} applies to a robot folder (robot.urdf "
                           "and robot.yaml)")


def task_argument(parser: argparse.ArgumentParser) -> None:
    """``--task``: what of the output frames a tree's path tracks."""
    parser.add_argument("--task", choices=("pose", "position"),
                        help="for a tree: track the output frames' whole poses or their origins "
                             "(default: pose where they make 6 motions each, else position)")


def joint_tokens(text: str) -> tuple[str, ...]:
    """Joint names or numbers separated by commas or spaces (``--scheme``)."""
    return tuple(t for t in text.replace(",", " ").split() if t)


def _numbers(text: str) -> tuple[float, ...]:
    try:
        values = tuple(float(t) for t in joint_tokens(text))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"comma-separated numbers are needed, got {text!r}") from None
    if not values or not all(abs(v) < float("inf") for v in values):  # NaN fails too
        raise argparse.ArgumentTypeError(f"finite numbers are needed, got {text!r}")
    return values


def add_fk(sub: Any) -> None:
    """The ``fk`` command and its arguments."""
    fk = command(sub, "fk", "Find where a tree with loops is when a scheme's motors take given "
                 "values (forward kinematics from the motors).",
                 "dualarm-opt fk --mechanism tests/data/gepetto/robot_delta --scheme "
                 "mot1_rod1,mot1_rod2 --actuated 0.1,0.2")
    fk.add_argument("--mechanism", required=True,
                    help="a robot folder DIR (robot.urdf and robot.yaml) or a tree file FILE.toml")
    fk.add_argument("--scheme", required=True, type=joint_tokens, metavar="JOINT[,JOINT...]",
                    help="the actuated joints: names, or 1-based numbers in the tree's order")
    fk.add_argument("--actuated", type=_numbers, metavar="V[,V...]",
                    help="the motors' values at one point [rad, or mm for a prismatic joint], "
                         "in --scheme's order")
    fk.add_argument("--actuated-csv", metavar="FILE.csv",
                    help="the motors' values along a path: a column per motor named as the "
                         "joint (as ik --out writes them), a row per point")
    fk.add_argument("--configuration", metavar="FILE.json",
                    help="assemble from this configuration {\"q\": [...]} (the assembly mode; "
                         "default: the file's pose)")
    fk.add_argument("--mode", choices=MODES,
                    help="whose actuation margin is checked (default: output with an output "
                         "frame, else all)")
    tree_arguments(fk)
    fk.add_argument("--seed", type=int_in(0), default=0, help="seed of the assembly's restarts")
    output_arguments(fk, "FILE.csv", "write every joint, each output frame's origin [mm] and "
                     "the margin per point", json_help="print one JSON object")

