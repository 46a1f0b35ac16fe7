"""A user's whole study in one run: ``dualarm-opt study SPEC.toml --out DIR``.

The spec (TOML, every key optional but ``mechanism`` and ``trajectory``)::

    mechanism = "tests/data/gepetto/cassie_like"   # a built-in, FILE.toml, or a robot folder
    trajectory = "line:20,0,30"     # the output's (or the platform's) path around its pose
    payload_kg = 2.0                # a point mass at the output frame [kg]
    motor_mass_kg = 1.5             # each scheme's motors: a point mass at each of its joints
    rotor_inertia_kg_m2 = 0.01      # and a revolute motor's reflected rotor inertia
    mode = "output"                 # trees: all or output (default: output with an output frame)
    task = "position"               # pose or position (default: decided at the assembly)
    candidates = 10                 # the best valid schemes by score that compete
    per_limb = 4                    # actuators per group (a limb, a leg), or [4, 3]: one per
                                    # group; default the mechanism file's, else any split
    frames = 5                      # poses in the strip of the motion
    animation = true                # motion.gif
    meshes = true                   # the URDFs' visual meshes in robot.png
    output_frame = "foot_frame"     # trees: the output frames (default: the file's convention)
    solvers = ["exact", "ipopt"]    # the path's IK: exact (Newton), ipopt, or both; the
                                    # first is the study's, the others rank by Q beside it
    configuration = "paper-initial" # a named configuration to count the schemes at
                                    # (default: the assembly, or the home)
    designers = [2, 3, 4, 7, 8, 9, 10, 13]   # motors to compare with (names or 1-based
                                    # numbers; default the robot folder's motors)

    [weights]                       # optional: recommend by the weighted normalised sum of
    q_paper = 1.0                   # q_paper, peak_torque, peak_force, singularity_margin
    peak_torque = 0.5               # instead of the smallest Q

    [design]                        # optional, limbs mechanisms: the recommended scheme's
    objective = "q_paper"           # geometry optimised along the path (a design spec's
    starts = 2                      # keys but mechanism, trajectories, scheme, payload_kg:
    [design.parameters.l2_mm]       # dualarm_opt.design.spec)
    lower = 100.0
    upper = 400.0

Every mechanism runs as a tree with loop closures: a robot folder or tree
file as it is, a limbs-and-platform mechanism through
:func:`~dualarm_opt.mechanism.tree.from_limbs.limbs_tree` with the platform
as its output (mode ``all``, the paper's). The steps: the assembly (or the
home, for limbs), the mobility and the valid schemes at the assembly or the
named ``configuration`` (the designers', from the robot folder or the spec),
the output path by closed-loop IK, the candidates ranked along it by Q with
each motor's loads under the payload and the motors' masses, their margins
and transmission, the optimised geometry with ``[design]``, and the
pictures. Everything is
written at once (:func:`~dualarm_opt.outputs.write_all_atomic`): a bad spec
or a failure writes nothing.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from dualarm_opt.app.progress import Progress, no_progress
from dualarm_opt.app.study import open_study
from dualarm_opt.app.tree_run import TREE_SOLVERS, default_task, scheme_joints
from dualarm_opt.arrays import FloatArray
from dualarm_opt.design.spec import DesignSpec, study_design_spec
from dualarm_opt.exceptions import DualArmOptError, InputFileError, InvalidParameterError
from dualarm_opt.files import read_toml
from dualarm_opt.home.assembly import Assembly, assemble, loop_gaps
from dualarm_opt.mechanism import BUILTIN_MECHANISMS
from dualarm_opt.mechanism.tree import TreeMechanism, is_tree_spec, limbs_tree, load_tree
from dualarm_opt.physics.dynamics import Motors
from dualarm_opt.physics.statics import Payload
from dualarm_opt.schemes import Mode, TreeSchemes, rank_tree_schemes
from dualarm_opt.selection.criteria import check_weights
from dualarm_opt.selection.pareto import recommend
from dualarm_opt.selection.tree_selection import (
    PARETO_CRITERIA,
    LoadCase,
    TreeCandidate,
    q_indices,
    rank_on_path,
)
from dualarm_opt.solvers.closed_loop import (
    ClosedLoopProblem,
    OutputPath,
    Task,
)
from dualarm_opt.trajectory.output_paths import OutputPathTargets, output_path

if TYPE_CHECKING:
    from dualarm_opt.app.design_run import DesignRun


@dataclass(frozen=True)
class StudySpec:
    """A study's spec (module docstring); the defaults are those of the commands."""

    mechanism: str
    trajectory: str
    payload_kg: float = 0.0
    motor_mass_kg: float = 0.0
    rotor_inertia_kg_m2: float = 0.0
    mode: Mode | None = None
    task: Task | None = None
    candidates: int = 10
    per_limb: int | tuple[int, ...] | None = None
    frames: int = 5
    animation: bool = True
    meshes: bool = True
    output_frame: str | None = None
    solvers: tuple[str, ...] = ("exact",)
    weights: dict[str, float] | None = None
    configuration: str | None = None
    designers: tuple[str, ...] | None = None
    design: DesignSpec | None = None


def _checked_value(name: str, value: Any, kind: type, file: Path) -> Any:
    if kind is float and isinstance(value, int) and not isinstance(value, bool):
        value = float(value)
    if not isinstance(value, kind) or (kind is not bool and isinstance(value, bool)):
        raise InputFileError(f"{file}: {name} must be a {kind.__name__}, got {value!r}")
    return value


def _per_limb(value: Any, file: Path) -> int | tuple[int, ...]:
    """``per_limb``: a count, or one count per group, each an integer in 0-1000."""
    counts = value if isinstance(value, list) else [value]
    if not counts or not all(isinstance(c, int) and not isinstance(c, bool) and 0 <= c <= 1000
                             for c in counts):
        raise InputFileError(f"{file}: per_limb must be a count or a list of counts (integers "
                             f"in 0-1000), got {value!r}")
    return tuple(counts) if isinstance(value, list) else int(value)


def _design(values: dict[str, Any], file: Path) -> DesignSpec:
    """The ``[design]`` table, checked against the mechanism's parameters and the payload."""
    mechanism = values["mechanism"]
    if is_tree_spec(mechanism):
        raise InputFileError(f"{file}: [design] takes a limbs mechanism (a built-in or a "
                             "mechanism file); a tree's geometry is not a design parameter")
    payload_kg = values.get("payload_kg", 0.0)
    try:
        return study_design_spec(
            values["design"], mechanism if mechanism in BUILTIN_MECHANISMS else Path(mechanism),
            Payload(mass_kg=payload_kg) if payload_kg else None)
    except DualArmOptError as exc:
        raise InputFileError(f"{file}: [design] {str(exc).removeprefix('design: ')}") from None


def load_study_spec(path: str | Path) -> StudySpec:
    """The spec of a study file; an unknown key, a wrong type or a bad value names itself."""
    file = Path(path)
    data = read_toml(file, "study spec")
    known = {f.name: f for f in fields(StudySpec)}
    unknown = sorted(set(data) - set(known))
    if unknown:
        raise InputFileError(f"{file}: unknown key {unknown[0]!r}; keys: {', '.join(known)}")
    for required in ("mechanism", "trajectory"):
        if required not in data:
            raise InputFileError(f"{file}: {required} is missing")
    kinds = {"mechanism": str, "trajectory": str, "payload_kg": float, "motor_mass_kg": float,
             "rotor_inertia_kg_m2": float, "mode": str, "task": str,
             "candidates": int, "frames": int, "animation": bool, "meshes": bool,
             "output_frame": str, "solvers": list, "weights": dict, "configuration": str,
             "designers": list, "design": dict}
    values: dict[str, Any] = {
        k: _per_limb(v, file) if k == "per_limb" else _checked_value(k, v, kinds[k], file)
        for k, v in data.items()}
    if not 0 <= values.get("payload_kg", 0.0) < 1e6:
        raise InputFileError(f"{file}: payload_kg must be in [0, 1e6) kg")
    try:
        Motors(values.get("motor_mass_kg", 0.0), values.get("rotor_inertia_kg_m2", 0.0))
    except DualArmOptError as exc:
        raise InputFileError(f"{file}: motor_mass_kg, rotor_inertia_kg_m2: {exc}") from None
    for key, low in (("candidates", 1), ("frames", 2)):
        if key in values and not low <= values[key] <= 1000:
            raise InputFileError(f"{file}: {key} must be an integer in {low}-1000")
    if values.get("mode") not in (None, "all", "output") or values.get("task") not in (
            None, "pose", "position"):
        raise InputFileError(f"{file}: mode is all or output, task pose or position")
    if "solvers" in values:
        solvers = values["solvers"]
        names = set(TREE_SOLVERS)
        if not solvers or not all(isinstance(n, str) for n in solvers) or len(
                set(solvers)) != len(solvers) or not set(solvers) <= names:
            raise InputFileError(f"{file}: solvers must be distinct names of "
                                 f"{', '.join(TREE_SOLVERS)}, got {solvers!r}")
        values["solvers"] = tuple(solvers)
    if "designers" in values:
        tokens = values["designers"]
        if not tokens or not all(isinstance(t, str | int) and not isinstance(t, bool)
                                 for t in tokens):
            raise InputFileError(f"{file}: designers must be a list of joint names or numbers")
        values["designers"] = tuple(str(t) for t in tokens)
    if "weights" in values:
        try:
            check_weights(values["weights"], PARETO_CRITERIA)
        except DualArmOptError as exc:
            raise InputFileError(f"{file}: [weights] {str(exc).removeprefix('weights: ')}"
                                 ) from None
        values["weights"] = {k: float(v) for k, v in values["weights"].items()}
    mechanism = values["mechanism"]
    if not Path(mechanism).is_absolute() and (file.parent / mechanism).exists():
        mechanism = values["mechanism"] = str(file.parent / mechanism)  # beside the spec
    limbs = mechanism in BUILTIN_MECHANISMS or (Path(mechanism).is_file()
                                                and not is_tree_spec(mechanism))
    if "output_frame" in values and limbs:
        raise InputFileError(f"{file}: output_frame applies to a robot folder (robot.urdf and "
                             "robot.yaml) or a tree file; a limbs mechanism's output is its "
                             "platform")
    if "design" in values:
        values["design"] = _design(values, file)
    return StudySpec(**values)


@dataclass(frozen=True)
class SolverCheck:
    """The path by another solver, and the candidates' Q along it.

    Attributes
    ----------
    solver
        The solver's name (:data:`~dualarm_opt.app.tree_run.TREE_SOLVERS`).
    solution
        Its closed-loop IK along the path.
    q_index
        Each candidate's Q along it, in the ranking's order [rad²/s⁴, mm²/s⁴].
    largest_gap
        The largest joint difference from the study's path [rad, or mm].
    """

    solver: str
    solution: OutputPath
    q_index: FloatArray
    largest_gap: float


@dataclass(frozen=True)
class MechanismStudy:
    """Every result of a study, as its files show them.

    Attributes
    ----------
    spec
        The spec.
    tree
        The mechanism as a tree.
    assembly
        Its assembly (or its closed home, for limbs).
    schemes
        Mobility, valid schemes, the designers' verdict.
    path
        The output path, and the configurations along it.
    solution
        The closed-loop IK along the path.
    ranking
        The candidates ranked along the path.
    recommended
        The recommended candidate's place in the ranking: the first (the
        smallest Q), or the weighted rule's choice with ``weights``.
    design
        With a ``[design]`` table, the recommended scheme's optimised
        geometry along the path.
    checks
        The path by each further solver of ``solvers``, and the candidates'
        Q along it.
    """

    spec: StudySpec
    tree: TreeMechanism
    assembly: Assembly
    schemes: TreeSchemes
    path: OutputPathTargets
    solution: OutputPath
    ranking: tuple[TreeCandidate, ...]
    recommended: int = 0
    design: DesignRun | None = None
    checks: tuple[SolverCheck, ...] = ()

    @property
    def margins(self) -> FloatArray:
        """Each candidate's margin at every point (candidates, points), the ranking's order."""
        return np.array([c.margins for c in self.ranking])

    @property
    def best(self) -> TreeCandidate:
        """The recommended candidate."""
        return self.ranking[self.recommended]


PerGroup = int | tuple[int, ...] | None


def _tree(spec: StudySpec) -> tuple[TreeMechanism, Assembly, PerGroup]:
    """The tree, its closed configuration and the actuators per group.

    A tree is assembled; a limbs mechanism closes at its home, and its
    file's ``per_limb`` is the default.
    """
    if is_tree_spec(spec.mechanism):
        tree = load_tree(spec.mechanism, spec.output_frame)
        return tree, assemble(tree), spec.per_limb
    study = open_study(spec.mechanism)
    tree = limbs_tree(study.mechanism, platform_output=True)
    per_group = spec.per_limb if spec.per_limb is not None else study.defaults.per_limb
    home = study.mechanism.home_configuration
    gaps = loop_gaps(tree, home)
    if gaps.closed:
        return tree, Assembly(home, gaps, gaps, 0, 0, 0), per_group
    return tree, assemble(tree, home), per_group


def _counted_at(tree: TreeMechanism, spec: StudySpec, q0: FloatArray) -> FloatArray:
    """The configuration the schemes are counted at: the spec's named one, or ``q0``."""
    if spec.configuration is None:
        return q0
    if spec.configuration not in tree.configurations:
        raise InvalidParameterError(
            f"configuration {spec.configuration!r} is not one of {tree.name}'s: "
            f"{', '.join(tree.configurations)}", parameter="configuration")
    return np.asarray(tree.configurations[spec.configuration], dtype=float)


def _designers(tree: TreeMechanism, tokens: tuple[str, ...]) -> tuple[int, ...]:
    """The spec's ``designers`` as joints (0-based); a bad one names the key."""
    try:
        return scheme_joints(tree, tokens)
    except InvalidParameterError as exc:
        raise InvalidParameterError(f"designers: {str(exc).removeprefix('scheme: ')}",
                                    parameter="designers") from None


def _no_scheme(tree: TreeMechanism, spec: StudySpec, schemes: TreeSchemes) -> str:
    """Why no candidate competes: no valid scheme at the configuration the schemes are counted."""
    where = f"`{spec.configuration}`" if spec.configuration else "the assembly"
    text = (f"{tree.name}: no valid scheme in mode {schemes.mode} at {where} (mobility "
            f"{schemes.analysis.mobility}, per group "
            f"{list(schemes.per_group) if schemes.per_group else 'any split'})")
    if spec.configuration is not None:
        gaps = loop_gaps(tree, tree.configurations[spec.configuration])
        if not gaps.closed:
            text += f"; its loops are open by {gaps.worst_mm:.3g} mm"
    return text


def run_mechanism_study(spec: StudySpec, progress: Progress = no_progress) -> MechanismStudy:
    """Every step of the study (module docstring).

    ``progress`` shows one stage of four steps (the assembly, the schemes,
    the path, the candidates), then the design's stages.
    """
    with progress(4, "study", "step") as step:
        tree, assembly, per_group = _tree(spec)
        if spec.designers is not None:
            tree = tree.with_motors(_designers(tree, spec.designers))
        q0 = assembly.configuration
        step(0)
        mode: Mode = spec.mode or ("output" if tree.output_frames and is_tree_spec(spec.mechanism)
                                   else "all")
        schemes = rank_tree_schemes(tree, _counted_at(tree, spec, q0), mode=mode,
                                    k=spec.candidates, per_group=per_group)
        step(1)
        path = output_path(tree, q0, spec.trajectory)
        problem = ClosedLoopProblem(tree, q0, spec.task or default_task(tree, q0))
        solutions = [TREE_SOLVERS[name](problem, q0, path.targets) for name in spec.solvers]
        step(2)
        loads = LoadCase(spec.payload_kg, Motors(spec.motor_mass_kg, spec.rotor_inertia_kg_m2))
        ranking = tuple(rank_on_path(tree, schemes, solutions[0].q, path.trajectory, loads))
        if not ranking:
            raise InvalidParameterError(_no_scheme(tree, spec, schemes), parameter="configuration")
        checks = tuple(
            SolverCheck(name, other, q_indices(other.q, path.trajectory,
                                               [c.joints for c in ranking]),
                        float(np.abs(other.q - solutions[0].q).max()))
            for name, other in zip(spec.solvers[1:], solutions[1:], strict=True))
        step(3)
    chosen = 0 if spec.weights is None else recommend(
        [c.criteria for c in ranking],
        PARETO_CRITERIA, weights=spec.weights).index
    optimised = None
    if spec.design is not None:
        from dualarm_opt.app.design_run import run_design  # Dask: only a design needs it

        scheme = tuple(j + 1 for j in ranking[chosen].joints)
        optimised = run_design(replace(spec.design, trajectories=(path.trajectory,),
                                       scheme=scheme), progress=progress)
    return MechanismStudy(spec, tree, assembly, schemes, path, solutions[0], ranking, chosen,
                          optimised, checks)
