"""An independent, Pinocchio-only reference for closed-loop robots (test helper).

The robots are those of Gepetto's example-parallel-robots (``tests/data/gepetto``,
see its NOTICE): a folder holds ``robot.urdf`` and ``robot.yaml``. The YAML gives

``closed_loop``
    pairs of Pinocchio frame names that the closed loops hold together;
``type``
    per loop, ``6d`` (the two frames coincide: position and orientation) or ``3d``
    (their origins coincide), any case; a missing list means ``6d`` for all, as in
    the upstream loader;
``name_mot``
    motor identifiers: a joint is a motor when one identifier is a *substring* of its
    name (the rule of toolbox-parallel-robots' ``ActuationModel``);
``joint_name`` / ``joint_type`` (optional)
    re-typed joints: ``SPHERICAL``, ``UJOINT_<ab>`` (two revolute joints about the
    joint frame's ``a`` then ``b`` axis, named ``<name>_<a>`` and ``<name>_<b>``) or
    ``FIXED`` (locked at the neutral configuration).

This module does not import ``dualarm_opt``: it is the yardstick the library is
compared with. Its choices, beside upstream's ``completeRobotLoader``
(``example_parallel_robots/loader_tools.py``):

* The model is ``pin.buildModelFromUrdf`` (no geometry, no meshes); re-typing is done
  as upstream does it (a new ``pin.Model`` for ``SPHERICAL``/``UJOINT``,
  ``pin.buildReducedModel`` for ``FIXED``), but the ``FIXED`` joints are looked up by
  name in the re-typed model (upstream uses their id in the original model, which is
  off when a ``UJOINT`` comes before them). Upstream's further ``simplifyModel``
  (three massless revolute joints with concurrent axes -> one spherical joint) is not
  done: the kinematics and the velocity count ``nv`` are the same, only ``nq`` differs.
  A ``joint_name`` that is no joint of the URDF is skipped, as upstream skips it, and
  listed in :attr:`PinocchioRobot.ignored_retypes`.
* The loop-closure Jacobian is built from ``pin.getFrameJacobian`` in
  ``pin.LOCAL_WORLD_ALIGNED``, not from ``pin.RigidConstraintModel`` and
  ``pin.getConstraintsJacobian``: the frame Jacobians are the most basic, most tested
  quantity of Pinocchio, the same for every version since 2.x, and independent of the
  constraint module's conventions (reference frame, sign, which of the two frames the
  twist is expressed at), which are what a library under test tends to get wrong.
* A URDF revolute/prismatic joint without ``lower``/``upper`` gets the bounds
  ``0``/``0`` from Pinocchio; such a degenerate interval (lower >= upper) is read as
  "no limit given". Only one-coordinate joints (``nq == nv == 1``) are clamped; the
  coordinates of continuous, spherical, planar and free-flyer joints are not.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np
import pinocchio as pin
import yaml

#: Names of the output frame, by the convention of example-parallel-robots.
OUTPUT_FRAME_NAMES: tuple[str, ...] = ("foot_frame", "effector_frame", "eff_frame")

LoopKind = Literal["6d", "3d"]

_UJOINT_AXES = {"X": pin.JointModelRX, "Y": pin.JointModelRY, "Z": pin.JointModelRZ}
#: Joints whose velocity coordinates are all translations (m/s).
_PRISMATIC = ("JointModelPX", "JointModelPY", "JointModelPZ", "JointModelPrismaticUnaligned")


@dataclass(frozen=True, eq=False)
class PinocchioRobot:
    """A closed-loop robot as Pinocchio sees it (no ``pin.Data`` is kept).

    Attributes
    ----------
    name : str
        The robot's folder name.
    model : pin.Model
        The kinematic tree, re-typed as the YAML asks.
    loops : tuple of (str, str, {'6d', '3d'})
        The loops: the two frames held together and the kind of closure.
    motors : tuple of str
        The motor joints' names (substring rule), in the model's joint order.
    output_frame : str or None
        The first frame named one of :data:`OUTPUT_FRAME_NAMES`, else ``None``.
    ignored_retypes : tuple of str
        Names in ``joint_name`` that are no joint of the URDF: ignored, as upstream's
        loader ignores them.
    """

    name: str
    model: pin.Model
    loops: tuple[tuple[str, str, LoopKind], ...]
    motors: tuple[str, ...]
    output_frame: str | None
    ignored_retypes: tuple[str, ...] = ()


@dataclass(frozen=True)
class RankReport:
    """Ranks of a closed-loop robot's Jacobians at one configuration.

    Every matrix is made dimensionless before its rank is taken: the linear-velocity
    rows are divided by ``length_m`` and the translational velocity coordinates
    (prismatic joints, a free flyer's translation) multiplied by it. A rank counts the
    singular values above ``rtol`` times the largest; its *gap* is the ratio of the
    last singular value counted nonzero to the first counted zero (``inf`` when none
    is counted zero, ``nan`` when none is counted nonzero).

    Attributes
    ----------
    length_m : float
        The characteristic length used for the scaling [m].
    nv : int
        The number of velocity coordinates.
    closure_rows : int
        The rows of the closure Jacobian (6 per 6d loop, 3 per 3d loop).
    closure_rank : int
        Its rank.
    closure_gap : float
        Its decision gap.
    mobility : int
        ``nv - closure_rank``: the dimension of the closure Jacobian's null space.
    output_frame : str or None
        The output frame, if any.
    output_mobility : int or None
        The rank of ``J_out @ N`` (``N`` an orthonormal null-space basis).
    output_gap : float or None
        Its decision gap.
    idle : int or None
        ``mobility - output_mobility``: motions that do not move the output frame.
    motors : tuple of str
        The designers' motor joints.
    motor_dofs : int
        Their velocity coordinates (the rows of ``N_A = N[motors, :]``).
    motors_rank : int
        The rank of ``N_A``.
    motors_gap : float
        Its decision gap.
    valid_all : bool
        ``N_A`` square and invertible: locking the motors, nothing moves.
    valid_output : bool or None
        ``J_out`` maps the null space of ``N_A`` to zero (locking the motors, the
        output frame cannot move) and ``motor_dofs == output_mobility``.
    output_leak : float or None
        The largest singular value of ``J_out @ N @ K`` (``K`` a basis of the null
        space of ``N_A``) over the largest of ``J_out @ N``; ``0.0`` when ``K`` is
        empty. ``valid_output`` asks ``output_leak <= rtol``.
    """

    length_m: float
    nv: int
    closure_rows: int
    closure_rank: int
    closure_gap: float
    mobility: int
    output_frame: str | None
    output_mobility: int | None
    output_gap: float | None
    idle: int | None
    motors: tuple[str, ...]
    motor_dofs: int
    motors_rank: int
    motors_gap: float
    valid_all: bool
    valid_output: bool | None
    output_leak: float | None


# --------------------------------------------------------------------------- loading


def _retype(
    model: pin.Model, names: list[str], types: list[str]
) -> tuple[pin.Model, tuple[str, ...]]:
    """Re-type joints as upstream's ``completeRobotLoader`` does.

    Parameters
    ----------
    model : pin.Model
        The model built from the URDF.
    names : list of str
        The joints to re-type.
    types : list of str
        Their new types: ``SPHERICAL``, ``UJOINT_<ab>`` or ``FIXED``.

    Returns
    -------
    model : pin.Model
        The re-typed model.
    ignored : tuple of str
        The names that are no joint of ``model`` (skipped, as upstream does).

    Raises
    ------
    ValueError
        For an unknown type or lists of unequal lengths.
    """
    if len(names) != len(types):
        raise ValueError("joint_name and joint_type differ in length")
    kinds: dict[str, str] = {}
    ignored: list[str] = []
    for name, kind in zip(names, types, strict=True):
        kind = str(kind).upper()
        if not model.existJointName(name):
            ignored.append(str(name))
            continue
        ujoint = kind.startswith("UJOINT_") and len(kind) == 9
        if kind not in ("SPHERICAL", "FIXED") and not (
            ujoint and kind[-2] in _UJOINT_AXES and kind[-1] in _UJOINT_AXES
        ):
            raise ValueError(f"unknown joint_type {kind!r} for {name!r}")
        kinds[name] = kind

    new = pin.Model()
    new.name = model.name
    last_of: dict[str, str] = {"universe": "universe"}  # old joint name -> new child-most
    for j in range(1, model.njoints):
        name = model.names[j]
        parent = new.getJointId(last_of[model.names[model.parents[j]]])
        place = model.jointPlacements[j]
        joint = model.joints[j]
        new_name = name
        kind = kinds.get(name, "")
        if kind == "SPHERICAL":
            joint = pin.JointModelSpherical()
        elif kind.startswith("UJOINT_"):
            a, b = kind[-2], kind[-1]
            parent = new.addJoint(parent, _UJOINT_AXES[a](), place, f"{name}_{a}")
            joint = _UJOINT_AXES[b]()
            place = pin.SE3.Identity()
            new_name = f"{name}_{b}"
        jid = new.addJoint(parent, joint, place, new_name)
        new.appendBodyToJoint(jid, model.inertias[j], pin.SE3.Identity())
        last_of[name] = new_name

    lower, upper = new.lowerPositionLimit.copy(), new.upperPositionLimit.copy()
    for j in range(1, model.njoints):  # the limits of the joints kept as they were
        name = model.names[j]
        if name in kinds and kinds[name] != "FIXED":
            continue
        k, n = new.idx_qs[new.getJointId(name)], model.nqs[j]
        lower[k : k + n] = model.lowerPositionLimit[model.idx_qs[j] : model.idx_qs[j] + n]
        upper[k : k + n] = model.upperPositionLimit[model.idx_qs[j] : model.idx_qs[j] + n]
    new.lowerPositionLimit, new.upperPositionLimit = lower, upper

    for frame in list(model.frames)[1:]:  # frame 0 is the universe, already in ``new``
        joint_name = model.names[frame.parentJoint]
        kind = kinds.get(joint_name, "")
        if frame.type == pin.FrameType.JOINT and kind.startswith("UJOINT_"):
            for axis in kind[-2:]:
                sub = f"{joint_name}_{axis}"
                new.addFrame(
                    pin.Frame(sub, new.getJointId(sub), pin.SE3.Identity(), pin.FrameType.JOINT),
                    False,
                )
            continue
        parent = new.getJointId(last_of[joint_name])
        new.addFrame(
            pin.Frame(frame.name, parent, frame.placement, frame.type, frame.inertia), False
        )

    fixed = [new.getJointId(n) for n, k in kinds.items() if k == "FIXED"]
    if fixed:
        new = pin.buildReducedModel(new, fixed, pin.neutral(new))
    return new, tuple(ignored)


def load_pinocchio(folder: str | Path) -> PinocchioRobot:
    """Load a robot of example-parallel-robots' layout with Pinocchio only.

    Parameters
    ----------
    folder : str or Path
        A folder holding ``robot.urdf`` and ``robot.yaml``.

    Returns
    -------
    PinocchioRobot
        The model (no geometry), its loops, motors and output frame.

    Raises
    ------
    ValueError
        A loop frame that is not in the model, an unknown loop kind, or a bad
        re-typing (an unknown ``joint_type``; a ``joint_name`` that is no joint of the
        URDF is skipped and listed in ``ignored_retypes``).
    """
    folder = Path(folder)
    model = pin.buildModelFromUrdf(str(folder / "robot.urdf"))
    spec = yaml.safe_load((folder / "robot.yaml").read_text()) or {}
    ignored: tuple[str, ...] = ()
    if spec.get("joint_name"):
        names, types = list(spec["joint_name"]), list(spec.get("joint_type") or [])
        model, ignored = _retype(model, names, types)

    pairs = spec.get("closed_loop") or []
    kinds = spec.get("type") or ["6d"] * len(pairs)
    if len(kinds) != len(pairs):
        raise ValueError(f"{len(pairs)} loops but {len(kinds)} types")
    loops: list[tuple[str, str, LoopKind]] = []
    for (frame_a, frame_b), kind in zip(pairs, kinds, strict=True):
        kind = str(kind).lower()
        if kind not in ("6d", "3d"):
            raise ValueError(f"unknown loop type {kind!r}")
        for frame in (frame_a, frame_b):
            if not model.existFrame(frame):
                raise ValueError(f"loop frame {frame!r} is not in the model")
        loops.append((str(frame_a), str(frame_b), "6d" if kind == "6d" else "3d"))

    ids = [str(m) for m in spec.get("name_mot") or []]
    motors = tuple(n for n in list(model.names)[1:] if any(m in n for m in ids))
    output = next((f.name for f in model.frames if f.name in OUTPUT_FRAME_NAMES), None)
    return PinocchioRobot(folder.name, model, tuple(loops), motors, output, ignored)


# ------------------------------------------------------------------------ kinematics


def _data_at(robot: PinocchioRobot, q: np.ndarray) -> pin.Data:
    """Forward kinematics, joint Jacobians and frame placements at ``q``."""
    q = np.asarray(q, dtype=float)
    if q.shape != (robot.model.nq,):
        raise ValueError(f"q has shape {q.shape}, the model wants ({robot.model.nq},)")
    data = robot.model.createData()
    pin.computeJointJacobians(robot.model, data, q)
    pin.updateFramePlacements(robot.model, data)
    return data


def _frame_jacobian(
    robot: PinocchioRobot, data: pin.Data, frame: str, ref: pin.ReferenceFrame
) -> np.ndarray:
    """A frame's 6 x nv Jacobian (linear rows first) from the joint Jacobians in ``data``."""
    fid = robot.model.getFrameId(frame)
    return np.array(pin.getFrameJacobian(robot.model, data, fid, ref))


def closure_jacobian(robot: PinocchioRobot, q: np.ndarray) -> np.ndarray:
    """Stacked loop-closure Jacobian, in ``pin.LOCAL_WORLD_ALIGNED``.

    For a 6d loop the 6 rows of ``J_a - J_b`` (linear rows first: the velocity of
    each frame's origin, in world axes, then the angular velocity); when the two
    origins coincide (the loop closed) it is the relative twist of the two frames.
    For a 3d loop the 3 linear rows of ``J_a - J_b``.

    Parameters
    ----------
    robot : PinocchioRobot
        The robot.
    q : np.ndarray
        A configuration, shape ``(model.nq,)``.

    Returns
    -------
    np.ndarray
        Shape ``(rows, model.nv)``; SI units (m/s and rad/s per unit joint velocity).
    """
    data = _data_at(robot, q)
    blocks = [np.zeros((0, robot.model.nv))]
    for frame_a, frame_b, kind in robot.loops:
        jac_a = _frame_jacobian(robot, data, frame_a, pin.LOCAL_WORLD_ALIGNED)
        jac_b = _frame_jacobian(robot, data, frame_b, pin.LOCAL_WORLD_ALIGNED)
        diff = jac_a - jac_b
        blocks.append(diff if kind == "6d" else diff[:3])
    return np.vstack(blocks)


def output_jacobian(robot: PinocchioRobot, q: np.ndarray) -> np.ndarray:
    """The output frame's 6 x nv Jacobian in ``pin.LOCAL_WORLD_ALIGNED``.

    Parameters
    ----------
    robot : PinocchioRobot
        The robot; it must have an output frame.
    q : np.ndarray
        A configuration, shape ``(model.nq,)``.

    Returns
    -------
    np.ndarray
        Shape ``(6, model.nv)``, linear rows first.

    Raises
    ------
    ValueError
        If the robot has no output frame.
    """
    if robot.output_frame is None:
        raise ValueError(f"{robot.name} has no output frame")
    data = _data_at(robot, q)
    return _frame_jacobian(robot, data, robot.output_frame, pin.LOCAL_WORLD_ALIGNED)


def _placements(robot: PinocchioRobot, data: pin.Data) -> list[tuple[pin.SE3, pin.SE3]]:
    """The world placements of each loop's two frames."""
    return [
        (data.oMf[robot.model.getFrameId(a)], data.oMf[robot.model.getFrameId(b)])
        for a, b, _ in robot.loops
    ]


def closure_residual(robot: PinocchioRobot, q: np.ndarray) -> np.ndarray:
    """The loops' closure residuals.

    A 6d loop gives ``pin.log6(oMa^-1 oMb)`` (6 values, linear first, in frame a's
    axes), a 3d loop ``oMa.translation - oMb.translation`` (world axes).

    Parameters
    ----------
    robot : PinocchioRobot
        The robot.
    q : np.ndarray
        A configuration, shape ``(model.nq,)``.

    Returns
    -------
    np.ndarray
        The stacked residuals [m, rad]; their rows match :func:`closure_jacobian`'s.
    """
    data = _data_at(robot, q)
    parts = [np.zeros(0)]
    for (o_m_a, o_m_b), (_, _, kind) in zip(_placements(robot, data), robot.loops, strict=True):
        if kind == "6d":
            parts.append(np.array(pin.log6(o_m_a.inverse() * o_m_b).vector))
        else:
            parts.append(np.array(o_m_a.translation - o_m_b.translation))
    return np.concatenate(parts)


def residual_jacobian(robot: PinocchioRobot, q: np.ndarray) -> np.ndarray:
    """The exact Jacobian of :func:`closure_residual` with respect to ``v``.

    A 6d loop: ``Jlog6(aMb) (J_b - Ad(bMa) J_a)`` with ``pin.LOCAL`` frame Jacobians;
    a 3d loop: the linear rows of ``J_a - J_b`` in ``pin.LOCAL_WORLD_ALIGNED``.

    Parameters
    ----------
    robot : PinocchioRobot
        The robot.
    q : np.ndarray
        A configuration, shape ``(model.nq,)``.

    Returns
    -------
    np.ndarray
        Shape ``(rows, model.nv)``: ``d residual(q + v) / dv`` at ``v = 0``
        (``q + v`` meaning ``pin.integrate``).
    """
    data = _data_at(robot, q)
    blocks = [np.zeros((0, robot.model.nv))]
    for (o_m_a, o_m_b), (frame_a, frame_b, kind) in zip(
        _placements(robot, data), robot.loops, strict=True
    ):
        if kind == "6d":
            a_m_b = o_m_a.inverse() * o_m_b
            jac_a = _frame_jacobian(robot, data, frame_a, pin.LOCAL)
            jac_b = _frame_jacobian(robot, data, frame_b, pin.LOCAL)
            relative = jac_b - a_m_b.inverse().toActionMatrix() @ jac_a
            blocks.append(np.array(pin.Jlog6(a_m_b)) @ relative)
        else:
            jac_a = _frame_jacobian(robot, data, frame_a, pin.LOCAL_WORLD_ALIGNED)
            jac_b = _frame_jacobian(robot, data, frame_b, pin.LOCAL_WORLD_ALIGNED)
            blocks.append((jac_a - jac_b)[:3])
    return np.vstack(blocks)


def _linear_rows(robot: PinocchioRobot) -> np.ndarray:
    """Mask of the closure rows that are lengths (linear velocities / translations)."""
    rows = [[True] * 3 + [False] * 3 if kind == "6d" else [True] * 3 for *_, kind in robot.loops]
    return np.array(list(itertools.chain.from_iterable(rows)), dtype=bool)


def _translational_dofs(model: pin.Model) -> np.ndarray:
    """Mask of the velocity coordinates that are translations."""
    mask = np.zeros(model.nv, dtype=bool)
    for j in range(1, model.njoints):
        short, k, n = model.joints[j].shortname(), model.idx_vs[j], model.nvs[j]
        if short in _PRISMATIC or short == "JointModelTranslation":
            mask[k : k + n] = True
        elif short == "JointModelFreeFlyer":
            mask[k : k + 3] = True
        elif short == "JointModelPlanar":
            mask[k : k + 2] = True
    return mask


def _clampable(model: pin.Model) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Indices in ``q`` of the limited one-coordinate joints, and their bounds."""
    index = [
        model.idx_qs[j]
        for j in range(1, model.njoints)
        if model.nqs[j] == 1
        and model.nvs[j] == 1
        and model.lowerPositionLimit[model.idx_qs[j]] < model.upperPositionLimit[model.idx_qs[j]]
    ]
    idx = np.array(index, dtype=int)
    return idx, model.lowerPositionLimit[idx], model.upperPositionLimit[idx]


def within_limits(robot: PinocchioRobot, q: np.ndarray, slack: float = 0.0) -> bool:
    """Whether ``q`` respects the limits that :func:`closing_configuration` enforces.

    Parameters
    ----------
    robot : PinocchioRobot
        The robot.
    q : np.ndarray
        A configuration, shape ``(model.nq,)``.
    slack : float, optional
        Tolerance on each bound.

    Returns
    -------
    bool
        True when every limited one-coordinate joint is within its bounds.
    """
    idx, lower, upper = _clampable(robot.model)
    q = np.asarray(q, dtype=float)
    return bool(np.all(q[idx] >= lower - slack) and np.all(q[idx] <= upper + slack))


def characteristic_length(robot: PinocchioRobot, q: np.ndarray) -> float:
    """The largest distance between joint origins and loop/output frame origins at ``q``.

    Parameters
    ----------
    robot : PinocchioRobot
        The robot.
    q : np.ndarray
        A configuration, shape ``(model.nq,)``.

    Returns
    -------
    float
        The length [m]; 1.0 when all those points coincide.
    """
    data = _data_at(robot, q)
    points = [np.array(data.oMi[j].translation) for j in range(1, robot.model.njoints)]
    names = [n for a, b, _ in robot.loops for n in (a, b)]
    if robot.output_frame is not None:
        names.append(robot.output_frame)
    points += [np.array(data.oMf[robot.model.getFrameId(n)].translation) for n in names]
    if len(points) < 2:
        return 1.0
    cloud = np.array(points)
    length = float(np.max(np.linalg.norm(cloud[:, None, :] - cloud[None, :, :], axis=-1)))
    return length if length > 1e-9 else 1.0


# ------------------------------------------------------------------------- assembly


def closing_configuration(
    robot: PinocchioRobot,
    q0: np.ndarray | None = None,
    iterations: int = 200,
    tol: float = 1e-12,
) -> tuple[np.ndarray, float]:
    """Close the loops by damped least squares (Levenberg-Marquardt), deterministically.

    From ``q0`` (default ``pin.neutral``, the URDF's pose), steps
    ``dv = -J^T (J J^T + lambda I)^-1 r`` on the residual of :func:`closure_residual`
    (its length rows divided by the robot's characteristic length at ``q0``) with its
    exact Jacobian :func:`residual_jacobian`; ``q <- pin.integrate(q, dv)`` clamped
    to the limited one-coordinate joints' bounds. A step is kept only if it lowers
    the residual; ``lambda`` is divided by 10 after a kept step, multiplied by 10
    after a refused one.

    Parameters
    ----------
    robot : PinocchioRobot
        The robot.
    q0 : np.ndarray, optional
        The starting configuration, shape ``(model.nq,)``.
    iterations : int, optional
        The most steps tried.
    tol : float, optional
        Stop when the residual's norm (m and rad together) is at most this.

    Returns
    -------
    q : np.ndarray
        The last accepted configuration, shape ``(model.nq,)``.
    residual : float
        The norm of its (unscaled) closure residual [m, rad].
    """
    model = robot.model
    q = pin.neutral(model) if q0 is None else np.array(q0, dtype=float)
    idx, lower, upper = _clampable(model)
    q[idx] = np.clip(q[idx], lower, upper)
    weight = np.where(_linear_rows(robot), 1.0 / characteristic_length(robot, q), 1.0)
    res = closure_residual(robot, q)
    cost = float(np.linalg.norm(weight * res))
    damping = 1e-6
    for _ in range(iterations):
        if res.size == 0 or float(np.linalg.norm(res)) <= tol:
            break
        jac = weight[:, None] * residual_jacobian(robot, q)
        hess = jac @ jac.T + damping * np.eye(jac.shape[0])
        step = -jac.T @ np.linalg.solve(hess, weight * res)
        trial = pin.integrate(model, q, step)
        trial[idx] = np.clip(trial[idx], lower, upper)
        trial_res = closure_residual(robot, trial)
        trial_cost = float(np.linalg.norm(weight * trial_res))
        if trial_cost < cost:
            q, res, cost = trial, trial_res, trial_cost
            damping = max(damping / 10.0, 1e-15)
        else:
            damping *= 10.0
            if damping > 1e10:
                break
    return q, float(np.linalg.norm(res))


# ---------------------------------------------------------------------------- ranks


def _rank_gap(matrix: np.ndarray, rtol: float) -> tuple[int, float, np.ndarray]:
    """Rank (singular values above ``rtol`` times the largest), gap and singular values."""
    if matrix.size == 0:
        return 0, float("inf"), np.zeros(0)
    sv = np.linalg.svd(matrix, compute_uv=False)
    if sv[0] == 0.0:
        return 0, float("nan"), sv
    rank = int(np.sum(sv > rtol * sv[0]))
    if rank == 0:
        return 0, float("nan"), sv
    if rank == sv.size or sv[rank] == 0.0:
        return rank, float("inf"), sv
    return rank, float(sv[rank - 1] / sv[rank]), sv


def _null_space(matrix: np.ndarray, rank: int, columns: int) -> np.ndarray:
    """An orthonormal basis (as columns) of the null space of a matrix of known rank."""
    if matrix.size == 0:
        return np.eye(columns)
    _, _, vt = np.linalg.svd(matrix)
    return np.array(vt[rank:].T)


def ranks(
    robot: PinocchioRobot,
    q: np.ndarray,
    length_m: float | None = None,
    rtol: float = 1e-9,
) -> RankReport:
    """Ranks of the closure and output Jacobians, and the designers' motors' validity.

    Parameters
    ----------
    robot : PinocchioRobot
        The robot.
    q : np.ndarray
        A configuration (normally a closed one), shape ``(model.nq,)``.
    length_m : float, optional
        The characteristic length [m]; default :func:`characteristic_length` at ``q``.
    rtol : float, optional
        The relative tolerance of every rank decision.

    Returns
    -------
    RankReport
        See its attributes.
    """
    model = robot.model
    length = characteristic_length(robot, q) if length_m is None else float(length_m)
    cols = np.where(_translational_dofs(model), length, 1.0)
    rows = np.where(_linear_rows(robot), 1.0 / length, 1.0)
    closure = rows[:, None] * closure_jacobian(robot, q) * cols[None, :]
    c_rank, c_gap, _ = _rank_gap(closure, rtol)
    basis = _null_space(closure, c_rank, model.nv)
    mobility = model.nv - c_rank

    motor_idx = [
        model.idx_vs[model.getJointId(m)] + k
        for m in robot.motors
        for k in range(model.nvs[model.getJointId(m)])
    ]
    n_a = basis[motor_idx, :]
    m_rank, m_gap, _ = _rank_gap(n_a, rtol)
    valid_all = len(motor_idx) == mobility and m_rank == mobility

    out_mob: int | None = None
    out_gap: float | None = None
    idle: int | None = None
    valid_output: bool | None = None
    leak: float | None = None
    if robot.output_frame is not None:
        out_rows = np.array([1.0 / length] * 3 + [1.0] * 3)
        out = out_rows[:, None] * output_jacobian(robot, q) * cols[None, :]
        out_n = out @ basis
        out_mob, out_gap, out_sv = _rank_gap(out_n, rtol)
        idle = mobility - out_mob
        kernel = _null_space(n_a, m_rank, mobility) if n_a.size else np.eye(mobility)
        if kernel.shape[1] == 0 or out_sv.size == 0 or out_sv[0] == 0.0:
            leak = 0.0
        else:
            leak = float(np.linalg.norm(out_n @ kernel, 2) / out_sv[0])
        valid_output = leak <= rtol and len(motor_idx) == out_mob

    return RankReport(
        length_m=length,
        nv=model.nv,
        closure_rows=closure.shape[0],
        closure_rank=c_rank,
        closure_gap=c_gap,
        mobility=mobility,
        output_frame=robot.output_frame,
        output_mobility=out_mob,
        output_gap=out_gap,
        idle=idle,
        motors=robot.motors,
        motor_dofs=len(motor_idx),
        motors_rank=m_rank,
        motors_gap=m_gap,
        valid_all=valid_all,
        valid_output=valid_output,
        output_leak=leak,
    )
