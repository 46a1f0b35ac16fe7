"""The ``draw`` command's arguments: the robot drawn, its motors marked, along a path."""

from __future__ import annotations

from typing import Any

from dualarm_opt.arguments.options import command, mechanism_argument
from dualarm_opt.arguments.trees import joint_tokens, task_argument, tree_arguments
from dualarm_opt.arguments.types import int_in


def add_draw(sub: Any) -> None:
    """The ``draw`` command and its arguments."""
    draw = command(sub, "draw", "Draw a mechanism at its home or assembly with a scheme's "
                   "motors marked, and along a trajectory (a strip of poses, an animation).",
                   "dualarm-opt draw --mechanism tests/data/gepetto/cassie_like --out leg.png "
                   "--trajectory line:20,0,30 --gif leg.gif")
    mechanism_argument(draw)
    draw.add_argument("--scheme", type=joint_tokens, metavar="JOINT[,JOINT...]",
                      help="the motors: joint names or 1-based numbers (default: the best "
                           "scheme by score)")
    draw.add_argument("--trajectory", help="draw the robot along this path too: a built-in's or "
                      "file's trajectory, or for a tree line:..., arc:... or a file of poses")
    draw.add_argument("--out", required=True, metavar="FILE.png", help="the robot's picture")
    draw.add_argument("--strip", metavar="FILE.png",
                      help="with --trajectory: a strip of poses along it")
    draw.add_argument("--gif", metavar="FILE.gif",
                      help="with --trajectory: an animation along it")
    draw.add_argument("--frames", type=int_in(2), default=5,
                      help="poses in the strip (default 5)")
    draw.add_argument("--no-meshes", dest="meshes", action="store_false",
                      help="leave out the URDFs' visual meshes (drawn where found)")
    draw.add_argument("--force", action="store_true", help="overwrite existing files")
    tree_arguments(draw)
    task_argument(draw)
    draw.add_argument("--seed", type=int_in(0), default=0, help="seed of a tree's assembly")


def add_study(sub: Any) -> None:
    """The ``study`` command and its arguments."""
    study = command(sub, "study", "Run a whole actuation study of any mechanism from one spec: "
                    "assembly, valid schemes, the path, the candidates ranked, the robot drawn.",
                    "dualarm-opt study my_study.toml --out my-study")
    study.add_argument("spec", metavar="SPEC.toml",
                       help="the study: mechanism, trajectory, payload_kg, mode, task, "
                            "candidates, frames, animation, output_frame")
    study.add_argument("--out", required=True, metavar="DIR",
                       help="the folder of report.md, the pictures and the data, written at "
                            "once at the end; an existing one is replaced only if it holds a "
                            "study's files and nothing else")
