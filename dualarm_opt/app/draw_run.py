"""The ``draw`` workflow: a mechanism drawn with a scheme's motors, and along a path.

Any mechanism: a built-in or a mechanism file (drawn as its tree,
:func:`~dualarm_opt.mechanism.tree.from_limbs.limbs_tree`, at its home), or
a tree (a robot folder or a tree file, at its assembly). The scheme is the
one given, else the best by score (for a tree in its default mode, with
the designers' motors beside it). With a trajectory, the poses along it:
the limbs' IK path of a built-in's or file's trajectory, or a tree's output
path (:func:`~dualarm_opt.app.tree_run.run_tree_ik`), each with the scheme's
actuation margin.
"""

from __future__ import annotations

from dataclasses import dataclass

from dualarm_opt.app.ik_run import IkOptions, run_ik
from dualarm_opt.app.study import open_study
from dualarm_opt.app.tree_run import (
    TreeMotionOptions,
    TreeOptions,
    run_tree_home,
    run_tree_ik,
    scheme_joints,
)
from dualarm_opt.arrays import FloatArray
from dualarm_opt.figures.robot import RobotDrawing, robot_drawing
from dualarm_opt.mechanism.tree import TreeMechanism, is_tree_spec, limbs_tree
from dualarm_opt.mechanism.visuals import Visuals, mechanism_visuals
from dualarm_opt.physics.closed_loop_fk import actuation_margin
from dualarm_opt.schemes import Mode, best_by_score, rank_tree_schemes


@dataclass(frozen=True)
class DrawOptions:
    """What to draw; each None takes the default.

    Attributes
    ----------
    tree
        How a tree is opened (:class:`~dualarm_opt.app.tree_run.TreeOptions`).
    scheme
        The motors: joint names or 1-based numbers (default: the best by score).
    trajectory
        A path to draw the robot along (default: none).
    meshes
        Whether to draw a tree's URDF visual meshes in the robot's picture
        (where their files are found, :mod:`~dualarm_opt.mechanism.visuals`).
    """

    tree: TreeOptions
    scheme: tuple[str, ...] | None = None
    trajectory: str | None = None
    meshes: bool = True


@dataclass(frozen=True)
class DrawRun:
    """The drawings made.

    Attributes
    ----------
    tree
        The mechanism as a tree.
    name
        The mechanism's name and the scheme's, for titles.
    drawing
        The robot at its home or assembly.
    path
        The robot at every point of the path (empty without one).
    margins
        The scheme's actuation margin at every point of the path.
    visuals
        The visual meshes drawn in the robot's picture and the files not
        found (None: none asked for, or no URDF file).
    """

    tree: TreeMechanism
    name: str
    drawing: RobotDrawing
    path: tuple[RobotDrawing, ...]
    margins: tuple[float, ...]
    visuals: Visuals | None = None


def _tree_and_path(spec: str, options: DrawOptions) -> tuple[TreeMechanism, FloatArray,
                                                             FloatArray | None, Mode]:
    """The tree, its drawn configuration and the path's configurations, and the mode."""
    if is_tree_spec(spec):
        path = None
        if options.trajectory is not None:
            motion = run_tree_ik(spec, TreeMotionOptions(options.tree, options.trajectory))
            tree, q, path = motion.tree, motion.assembly.configuration, motion.solution.q
        else:
            home = run_tree_home(spec, options.tree)
            tree, q = home.tree, home.assembly.configuration
        return tree, q, path, options.tree.mode or ("output" if tree.output_frames else "all")
    study = open_study(spec)
    tree = limbs_tree(study.mechanism)
    path = None
    if options.trajectory is not None:
        path = run_ik(study, IkOptions(trajectory=options.trajectory, solver="exact")).q
    return tree, study.mechanism.home_configuration, path, "all"


def run_draw(spec: str, options: DrawOptions) -> DrawRun:
    """Draw the mechanism ``spec`` names with its scheme's motors, and along the path."""
    tree, q, path, mode = _tree_and_path(spec, options)
    designers: tuple[int, ...] = tree.motors
    if options.scheme is not None:
        actuated = scheme_joints(tree, options.scheme)
    elif is_tree_spec(spec):
        ranked = rank_tree_schemes(tree, q, mode=mode, k=1)
        actuated = ranked.schemes[0] if ranked.schemes else ()
    else:
        study = open_study(spec)
        best = best_by_score(study.mechanism, q, per_limb=study.defaults.per_limb)
        actuated = best.schemes[0].positions if best.schemes else ()
    visuals = mechanism_visuals(tree.visuals) if options.meshes else None
    drawing = robot_drawing(tree, q, actuated, designers, visuals)
    poses = () if path is None else tuple(robot_drawing(tree, qi, actuated, designers)
                                         for qi in path)
    margins = () if path is None else tuple(actuation_margin(tree, qi, actuated, mode)
                                            for qi in path)
    names = ", ".join(tree.joint_names[j] for j in actuated)
    return DrawRun(tree, f"{tree.name}: motors {names}", drawing, poses, margins, visuals)
