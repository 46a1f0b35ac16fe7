"""The options of a robot folder (URDF + YAML): ``--output-frame``, ``--actuatable``, ``--mode``.

They apply to a robot folder only; a limbs-and-platform mechanism's own
options (``--min-score``, ``--all``) do not apply to one. Both mistakes are
one line naming the option.
"""

from __future__ import annotations

import argparse

from dualarm_opt.app.tree_run import DEFAULT_TOP, TreeOptions
from dualarm_opt.arguments.values import CliError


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
    for option in ("output_frame", "actuatable", "mode"):
        if getattr(args, option, None) is not None:
            raise CliError(f"--{option.replace('_', '-')} applies to a robot folder (robot.urdf "
                           "and robot.yaml)")
