"""The ``schemes`` and ``home`` workflows on a tree with loops (a robot folder).

A robot folder (``robot.urdf`` and ``robot.yaml``,
:func:`~dualarm_opt.mechanism.tree.robot_folder.load_robot_folder`) or a
tree file (:func:`~dualarm_opt.mechanism.tree.tree_file.load_tree_file`) is
opened with its output frame and the joints motors may go on, assembled
from the file's pose (or from a configuration file's), and its schemes
ranked at the assembly (:func:`~dualarm_opt.schemes.tree_schemes.rank_tree_schemes`).
"""

from __future__ import annotations

from dataclasses import dataclass

from dualarm_opt.exceptions import InputFileError
from dualarm_opt.files import number_array, read_json
from dualarm_opt.home.assembly import Assembly, assemble
from dualarm_opt.mechanism.tree import TreeMechanism, load_tree
from dualarm_opt.schemes.tree_schemes import TreeSchemes, rank_tree_schemes
from dualarm_opt.schemes.validity import Mode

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
