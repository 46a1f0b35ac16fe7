"""The ``schemes``, ``home``, ``ik`` and ``fk`` workflows on a tree with loops.

A robot folder (``robot.urdf`` and ``robot.yaml``,
:func:`~dualarm_opt.mechanism.tree.robot_folder.load_robot_folder`) or a
tree file (:func:`~dualarm_opt.mechanism.tree.tree_file.load_tree_file`) is
opened with its output frame and the joints motors may go on, assembled
from the file's pose (or from a configuration file's), and its schemes
ranked at the assembly (:func:`~dualarm_opt.schemes.tree_schemes.rank_tree_schemes`),
its output path solved from the assembly
(:mod:`~dualarm_opt.solvers.closed_loop`), or its configurations found from
a scheme's motor values (:mod:`~dualarm_opt.physics.closed_loop_fk`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.exceptions import InputFileError, InvalidParameterError
from dualarm_opt.files import number_array, read_csv_columns, read_json
from dualarm_opt.home.assembly import Assembly, assemble
from dualarm_opt.mechanism.tree import TreeMechanism, load_tree
from dualarm_opt.physics.closed_loop_fk import ForwardKinematics, forward_kinematics
from dualarm_opt.schemes import Mode, TreeSchemes, analyse_mobility, rank_tree_schemes
from dualarm_opt.selection.tree_selection import LoadCase, TreeCandidate, rank_on_path
from dualarm_opt.solvers.closed_loop import (
    ClosedLoopProblem,
    OutputPath,
    Task,
    solve_output_path_ipopt,
    track_output_path,
)
from dualarm_opt.trajectory.output_paths import OutputPathTargets, output_path

#: Schemes ranked by default.
DEFAULT_TOP = 5


@dataclass(frozen=True)
class TreeOptions:
    """How to open and analyse a robot folder; each None takes the default.

    Attributes
    ----------
    output_frame
        The output frame (default: the set's convention, ``foot_frame`` and the like).
    actuatable
        Patterns of the joints a motor may go on (default: every joint).
    configuration
        A JSON file ``{"q": [...]}`` to assemble from (default: the file's pose).
    mode
        ``all`` or ``output`` (default ``output`` with an output frame).
    top
        How many best schemes.
    per_group
        Actuators per group (the root's branches), or None: any split.
    seed
        Seeds the assembly's restarts and the count's random sets.
    """

    output_frame: str | None = None
    actuatable: tuple[str, ...] | None = None
    configuration: str | None = None
    mode: Mode | None = None
    top: int = DEFAULT_TOP
    per_group: int | tuple[int, ...] | None = None
    seed: int = 0


@dataclass(frozen=True)
class TreeRun:
    """A tree assembled.

    Attributes
    ----------
    tree
        The mechanism.
    assembly
        Its closing configuration and gaps.
    """

    tree: TreeMechanism
    assembly: Assembly


@dataclass(frozen=True)
class TreeSchemesRun(TreeRun):
    """A tree assembled, and its schemes there.

    Attributes
    ----------
    schemes
        The schemes at the assembly.
    """

    schemes: TreeSchemes


def _assembled(options: TreeOptions, spec: str) -> tuple[TreeMechanism, Assembly]:
    tree = load_tree(spec, options.output_frame,
                             None if options.actuatable is None else list(options.actuatable))
    start = None
    if options.configuration is not None:
        data = read_json(options.configuration, "configuration file")
        if not isinstance(data, dict) or "q" not in data:
            raise InputFileError(f"{options.configuration}: a configuration file of a tree is "
                                 f"{{\"q\": [{tree.n_joints} values, rad or mm]}}")
        start = tree.check_configuration(number_array(data["q"], "q", 1), "q")
    return tree, assemble(tree, start, seed=options.seed)


def run_tree_home(spec: str, options: TreeOptions) -> TreeRun:
    """Assemble the robot folder ``spec``."""
    tree, assembly = _assembled(options, spec)
    return TreeRun(tree, assembly)


def run_tree_schemes(spec: str, options: TreeOptions) -> TreeSchemesRun:
    """Assemble the robot folder ``spec`` and rank its schemes there."""
    tree, assembly = _assembled(options, spec)
    schemes = rank_tree_schemes(tree, assembly.configuration, mode=options.mode, k=options.top,
                                per_group=options.per_group, seed=options.seed)
    return TreeSchemesRun(tree, assembly, schemes)


@dataclass(frozen=True)
class TreeMotionOptions:
    """How a tree's output path is solved; each None takes the default.

    Attributes
    ----------
    tree
        How the tree is opened and assembled (:class:`TreeOptions`).
    trajectory
        The output path: ``line:...``, ``arc:...`` or a file of poses
        (:func:`~dualarm_opt.trajectory.output_paths.output_path`).
    task
        ``pose`` or ``position``; default ``pose`` where every output frame
        moves in 6 dimensions at the assembly, else ``position``.
    solver
        ``exact`` (Newton's method with least-norm steps) or ``ipopt``.
    """

    tree: TreeOptions
    trajectory: str
    task: Task | None = None
    solver: str = "exact"


@dataclass(frozen=True)
class TreeMotionRun(TreeRun):
    """A tree's output path solved.

    Attributes
    ----------
    path
        The output path: the first output frame's trajectory and every frame's targets.
    solution
        The configurations along it and their errors.
    """

    path: OutputPathTargets
    solution: OutputPath


#: The tree solvers, by the names ``--solver`` gives them.
TREE_SOLVERS = {"exact": track_output_path, "ipopt": solve_output_path_ipopt}


def default_task(tree: TreeMechanism, q: FloatArray) -> Task:
    """``pose`` where the output frames make 6 motions each at ``q``, else ``position``."""
    analysis = analyse_mobility(tree, q)
    return "pose" if analysis.output_mobility == 6 * len(tree.output_frames) else "position"


def run_tree_ik(spec: str, options: TreeMotionOptions) -> TreeMotionRun:
    """Assemble the tree ``spec`` names and solve its output path from the assembly."""
    if options.solver not in TREE_SOLVERS:
        raise InvalidParameterError(f"solver {options.solver!r}: a tree's output path is solved "
                                    f"by {', '.join(TREE_SOLVERS)}", parameter="solver")
    tree, assembly = _assembled(options.tree, spec)
    q0 = assembly.configuration
    path = output_path(tree, q0, options.trajectory)
    problem = ClosedLoopProblem(tree, q0, options.task or default_task(tree, q0))
    solution = TREE_SOLVERS[options.solver](problem, q0, path.targets)
    return TreeMotionRun(tree, assembly, path, solution)


@dataclass(frozen=True)
class TreeFkOptions:
    """A scheme's motors and their values along a path.

    Attributes
    ----------
    tree
        How the tree is opened and assembled (:class:`TreeOptions`); the
        margin checked is its mode's (default ``output`` with an output frame).
    scheme
        The actuated joints: names, or 1-based numbers in the tree's order.
    values
        Their values at one point [rad, or mm for a prismatic joint], in the
        scheme's order; or None with ``values_file``.
    values_file
        A CSV file with a column per actuated joint, named as the joint (as
        ``ik --out`` writes them), a row per point.
    """

    tree: TreeOptions
    scheme: tuple[str, ...]
    values: tuple[float, ...] | None = None
    values_file: str | None = None


@dataclass(frozen=True)
class TreeFkRun(TreeRun):
    """Forward kinematics from a scheme's motors.

    Attributes
    ----------
    actuated
        The actuated joints, 0-based, in the scheme's order.
    result
        The configurations, the output poses and the margins.
    """

    actuated: tuple[int, ...]
    result: ForwardKinematics


def scheme_joints(tree: TreeMechanism, scheme: tuple[str, ...]) -> tuple[int, ...]:
    """The joints (0-based) a scheme names: joint names, or 1-based numbers."""
    index = {n: k for k, n in enumerate(tree.joint_names)}
    joints = []
    for token in scheme:
        if token in index:
            joints.append(index[token])
        elif token.isdigit() and 1 <= int(token) <= tree.n_joints:
            joints.append(int(token) - 1)
        else:
            raise InvalidParameterError(f"scheme: {token!r} is neither a joint of {tree.name} "
                                        f"nor a joint number 1-{tree.n_joints}",
                                        parameter="scheme")
    if len(set(joints)) != len(joints) or not joints:
        raise InvalidParameterError("scheme: distinct joints are needed", parameter="scheme")
    return tuple(joints)


def _values(tree: TreeMechanism, actuated: tuple[int, ...], options: TreeFkOptions) -> FloatArray:
    names = [tree.joint_names[j] for j in actuated]
    if options.values is not None:
        if len(options.values) != len(actuated):
            raise InvalidParameterError(f"actuated: {len(actuated)} values are needed, one per "
                                        f"motor ({', '.join(names)})", parameter="actuated")
        return np.array([options.values], dtype=float)
    assert options.values_file is not None
    columns = read_csv_columns(options.values_file, names)
    return np.column_stack([columns[n] for n in names])


def run_tree_fk(spec: str, options: TreeFkOptions) -> TreeFkRun:
    """Where the tree ``spec`` names is when the scheme's motors take the values.

    From the assembly (its assembly mode), point after point.
    """
    tree, assembly = _assembled(options.tree, spec)
    actuated = scheme_joints(tree, options.scheme)
    values = _values(tree, actuated, options)
    mode = options.tree.mode or ("output" if tree.output_frames else "all")
    result = forward_kinematics(tree, actuated, values, assembly.configuration, mode)
    return TreeFkRun(tree, assembly, actuated, result)


@dataclass(frozen=True)
class TreeSelectOptions:
    """How a tree's candidate schemes are compared along its output path.

    Attributes
    ----------
    motion
        The output path and its solver (:class:`TreeMotionOptions`); the
        mode is its tree options' (default ``output`` with an output frame).
    candidates
        How many of the best valid schemes by score compete (the designers'
        motors join them where valid).
    payload_kg
        A point mass at the first output frame's origin [kg].
    """

    motion: TreeMotionOptions
    candidates: int = 10
    payload_kg: float = 0.0


@dataclass(frozen=True)
class TreeSelectRun(TreeMotionRun):
    """A tree's candidates ranked along its output path.

    Attributes
    ----------
    mode
        The validity mode of the candidates.
    ranking
        The candidates, best first (by Q, unbounded ones last).
    """

    mode: Mode
    ranking: tuple[TreeCandidate, ...]


def run_tree_select(spec: str, options: TreeSelectOptions) -> TreeSelectRun:
    """Solve the output path, then rank the best valid schemes and the designers' along it."""
    motion = run_tree_ik(spec, options.motion)
    tree, q = motion.tree, motion.solution.q
    mode = options.motion.tree.mode or ("output" if tree.output_frames else "all")
    ranked = rank_tree_schemes(tree, motion.assembly.configuration, mode=mode,
                               k=options.candidates)
    ranking = rank_on_path(tree, ranked, q, motion.path.trajectory,
                           LoadCase(options.payload_kg))
    return TreeSelectRun(tree, motion.assembly, motion.path, motion.solution, mode,
                         tuple(ranking))
