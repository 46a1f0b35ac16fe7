"""Symbolic kinematic model of the dual-arm robot (the model page, ``docs/model.md``).

The model is written once in CasADi symbols and compiled into functions:
the forward kinematics (FK) of one arm in its base frame, both tool poses in
the world frame, and the joint twists, which are *derived* from the symbolic
FK by differentiation. Units: mm, rad.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualarm_opt.checks import is_real
from dualarm_opt.exceptions import InputFileError, InvalidInputError, InvalidParameterError
from dualarm_opt.files import number_array, read_json
from dualarm_opt.kinematics import MappedFunctions, angular_jacobian, rows

FloatArray = NDArray[np.float64]

JOINTS_PER_ARM = 7
N_ARMS = 2
N_JOINTS = JOINTS_PER_ARM * N_ARMS

#: Joint limits of one arm, paper eq. (12) [rad].
PAPER_LOWER_LIMITS_RAD: tuple[float, ...] = (
    -np.pi / 2, 0.0, -2 * np.pi / 3, 0.0, -np.pi / 3, -np.pi, -np.pi / 2,
)
PAPER_UPPER_LIMITS_RAD: tuple[float, ...] = (
    np.pi / 2, 2 * np.pi / 3, 0.0, 2 * np.pi / 3, np.pi / 3, np.pi, np.pi / 3,
)


def rot_y(angle_rad: float) -> FloatArray:
    """Rotation matrix about Y by ``angle_rad`` [rad]."""
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(angle_rad: float) -> FloatArray:
    """Rotation matrix about Z by ``angle_rad`` [rad]."""
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _sym_rot_y(a: ca.SX) -> ca.SX:
    c, s = ca.cos(a), ca.sin(a)
    return ca.vertcat(ca.horzcat(c, 0, s), ca.horzcat(0, 1, 0), ca.horzcat(-s, 0, c))


def _sym_rot_z(a: ca.SX) -> ca.SX:
    c, s = ca.cos(a), ca.sin(a)
    return ca.vertcat(ca.horzcat(c, -s, 0), ca.horzcat(s, c, 0), ca.horzcat(0, 0, 1))


def default_grasp_rotation() -> FloatArray:
    """Default grasp rotation R_G = Rz(20 deg) Ry(-90 deg) of the model (``docs/model.md``)."""
    return rot_z(np.deg2rad(20.0)) @ rot_y(np.deg2rad(-90.0))


def as_array(values: ArrayLike, shape: tuple[int, ...], name: str) -> FloatArray:
    """Convert ``values`` to a finite float array of exactly ``shape``.

    ``-1`` in ``shape`` matches any length. Raises :class:`InvalidInputError`
    naming ``name`` on a wrong shape, NaN or infinity.
    """
    try:
        array = np.asarray(values, dtype=float)
    except (TypeError, ValueError, OverflowError) as exc:
        raise InvalidInputError(f"{name} is not numeric: {exc}") from exc
    if array.ndim != len(shape) or any(
        want not in (-1, got) for want, got in zip(shape, array.shape, strict=True)
    ):
        want_text = "x".join("N" if s == -1 else str(s) for s in shape)
        raise InvalidInputError(
            f"{name} must have shape ({want_text}), got {array.shape}"
        )
    if not np.all(np.isfinite(array)):
        raise InvalidInputError(f"{name} contains NaN or infinite values")
    return array


def as_rotations(values: ArrayLike, n: int, name: str) -> FloatArray:
    """Convert ``values`` to ``n`` rotation matrices, shape (n, 3, 3).

    Raises :class:`InvalidInputError` naming ``name`` and the first bad index
    when a matrix is not orthonormal with determinant +1 (tolerance 1e-9).
    """
    r = as_array(values, (n, 3, 3), name)
    error = np.abs(r @ np.swapaxes(r, 1, 2) - np.eye(3)).max(axis=(1, 2), initial=0.0)
    bad = np.flatnonzero((error > 1e-9) | (np.linalg.det(r) <= 0))
    if bad.size:
        raise InvalidInputError(f"{name} {bad[0]} is not a rotation matrix")
    return r


@dataclass(frozen=True)
class RobotParameters:
    """Geometric parameters and joint limits of the dual-arm robot.

    Attributes
    ----------
    l1_mm
        Long side of each parallelogram [mm].
    m_mm
        Radial offset of the grasp point [mm].
    l2_mm
        Distance from a grasp point to the platform centre [mm].
    l3_mm
        Half the distance between the two arm bases [mm].
    lower_limits_rad, upper_limits_rad
        Joint limits of one arm (7 values each) [rad].
    grasp_rotation
        Rotation R_G of the tool relative to the platform, as three rows.
    """

    l1_mm: float = 1200.0
    m_mm: float = 200.0
    l2_mm: float = 200.0
    l3_mm: float = 250.0
    lower_limits_rad: tuple[float, ...] = PAPER_LOWER_LIMITS_RAD
    upper_limits_rad: tuple[float, ...] = PAPER_UPPER_LIMITS_RAD
    grasp_rotation: tuple[tuple[float, ...], ...] = field(
        default_factory=lambda: tuple(map(tuple, default_grasp_rotation()))
    )

    def __post_init__(self) -> None:
        """Validate lengths, limits and the grasp rotation; store them as floats and tuples."""
        for name in ("l1_mm", "m_mm", "l2_mm", "l3_mm"):
            value = getattr(self, name)
            if not (is_real(value) and np.isfinite(value) and value > 0):
                raise InvalidParameterError(
                    f"{name} must be a finite positive length [mm], got {value!r}"
                )
            object.__setattr__(self, name, float(value))
        lower = _limits(self.lower_limits_rad, "lower_limits_rad")
        upper = _limits(self.upper_limits_rad, "upper_limits_rad")
        bad = np.flatnonzero(lower >= upper)
        if bad.size:
            j = int(bad[0])
            raise InvalidParameterError(
                f"joint {j + 1}: lower limit {lower[j]:.6g} rad must be below "
                f"upper limit {upper[j]:.6g} rad"
            )
        object.__setattr__(self, "lower_limits_rad", tuple(lower.tolist()))
        object.__setattr__(self, "upper_limits_rad", tuple(upper.tolist()))
        try:
            grasp = as_rotations(np.asarray(self.grasp_rotation, dtype=float)[None], 1,
                                 "grasp_rotation")[0]
        except (InvalidInputError, TypeError, ValueError) as exc:
            raise InvalidParameterError(f"grasp_rotation must be a rotation matrix: {exc}") from exc
        object.__setattr__(self, "grasp_rotation", tuple(map(tuple, grasp.tolist())))


def _limits(values: object, name: str) -> FloatArray:
    """One arm's joint limits as 7 finite floats [rad]."""
    items = list(values) if isinstance(values, Sequence | np.ndarray) else None
    if items is None or len(items) != JOINTS_PER_ARM or not all(map(is_real, items)):
        raise InvalidParameterError(
            f"{name} needs {JOINTS_PER_ARM} values (numbers [rad]), got {values!r}"
        )
    array = np.asarray(items, dtype=float)
    if not np.all(np.isfinite(array)):
        raise InvalidParameterError(f"{name} must be finite, got {values!r}")
    return array


class DualArmRobot:
    """The closed-chain dual-arm robot of ``docs/model.md``, compiled once into CasADi.

    Parameters
    ----------
    parameters
        Geometry and limits; the defaults are those of ``docs/model.md``.

    Examples
    --------
    >>> robot = DualArmRobot()
    >>> q = robot.initial_configuration()
    >>> robot.twists(q).shape
    (6, 14)
    """

    def __init__(self, parameters: RobotParameters | None = None) -> None:
        if parameters is not None and not isinstance(parameters, RobotParameters):
            raise InvalidParameterError(
                f"parameters must be a RobotParameters, got {type(parameters).__name__} "
                f"{parameters!r}"
            )
        self.parameters = parameters if parameters is not None else RobotParameters()
        self.lower_limits_rad = np.asarray(self.parameters.lower_limits_rad, dtype=float)
        self.upper_limits_rad = np.asarray(self.parameters.upper_limits_rad, dtype=float)
        self.grasp_rotation = np.asarray(self.parameters.grasp_rotation, dtype=float)
        p = self.parameters
        #: Base points A_1, A_2 in the world frame [mm], shape (2, 3).
        self.base_positions_mm = np.array([[0.0, p.l3_mm, 0.0], [0.0, -p.l3_mm, 0.0]])
        #: Grasp offsets of B_1, B_2 from the platform centre, platform frame [mm].
        self.grasp_offsets_mm = np.array([[0.0, p.l2_mm, 0.0], [0.0, -p.l2_mm, 0.0]])
        self._build()
        #: Mapped forms of the functions, built once per size.
        self.mapped = MappedFunctions()

    @property
    def n_joints(self) -> int:
        """Joints of the closed chain (14)."""
        return N_JOINTS

    @property
    def limb_slices(self) -> tuple[slice, ...]:
        """Where each arm's joints sit in the 14-joint vector."""
        return tuple(slice(a * JOINTS_PER_ARM, (a + 1) * JOINTS_PER_ARM) for a in range(N_ARMS))

    @property
    def arm_joints(self) -> int:
        """Joints of one arm (7); the IK solvers solve either arm in its base frame."""
        return JOINTS_PER_ARM

    @property
    def characteristic_length_mm(self) -> float:
        """Length 3 l1 + m that scales linear twist parts for rank tests [mm]."""
        return 3.0 * self.parameters.l1_mm + self.parameters.m_mm

    # ------------------------------------------------------------------ build
    def _build(self) -> None:
        p = self.parameters
        q = ca.SX.sym("q", JOINTS_PER_ARM)
        radial = p.l1_mm * (ca.cos(q[1]) + ca.cos(q[2]) + ca.cos(q[3])) + p.m_mm
        height = p.l1_mm * (ca.sin(q[1]) + ca.sin(q[2]) + ca.sin(q[3]))
        position = ca.vertcat(radial * ca.cos(q[0]), radial * ca.sin(q[0]), height)
        rotation = _sym_rot_z(q[0] + q[4]) @ _sym_rot_y(-q[5]) @ _sym_rot_z(q[6])
        #: FK of one arm: q (7) -> grasp point (3) [mm] in its base frame and
        #: the tool rotation as 9 entries, row by row.
        self.fk_function = ca.Function(
            "arm_fk", [q], [position, rows(rotation)], ["q"], ["p", "R"]
        )
        d_position = ca.jacobian(position, q)
        angular = angular_jacobian(rotation, q)
        #: Differential kinematics of one arm: q (7) -> linear velocity
        #: Jacobian dp/dq (3 x 7) [mm/rad] and angular Jacobian (3 x 7).
        self.jacobian_function = ca.Function(
            "arm_jacobian", [q], [d_position, angular], ["q"], ["Jp", "Jw"]
        )
        q14 = ca.SX.sym("q", N_JOINTS)
        positions, rotations, twists = [], [], []
        for arm in range(N_ARMS):
            qa = q14[arm * JOINTS_PER_ARM : (arm + 1) * JOINTS_PER_ARM]
            pa, ra = self.fk_function(qa)
            jp, jw = self.jacobian_function(qa)
            world_p = pa + ca.DM(self.base_positions_mm[arm])
            positions.append(world_p)
            rotations.append(ra)
            for j in range(JOINTS_PER_ARM):
                w = jw[:, j]
                twists.append(ca.vertcat(w, jp[:, j] - ca.cross(w, world_p)))
        #: Both tool poses in the world frame: q (14) -> p1, R1, p2, R2.
        self.poses_function = ca.Function(
            "tool_poses", [q14], [positions[0], rotations[0], positions[1], rotations[1]],
            ["q"], ["p1", "R1", "p2", "R2"],
        )
        #: Joint twists (omega; v) about the world origin: q (14) -> 6 x 14.
        self.twists_function = ca.Function(
            "twists", [q14], [ca.horzcat(*twists)], ["q"], ["S"]
        )

    # --------------------------------------------------------------- numeric
    def check_arm_configuration(self, q: ArrayLike, name: str = "q") -> FloatArray:
        """Validate one arm's 7 joint angles [rad] and return them as an array."""
        return as_array(q, (JOINTS_PER_ARM,), name)

    def arm_fk(self, q: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """FK of one arm in its base frame.

        Parameters
        ----------
        q
            7 joint angles [rad].

        Returns
        -------
        position, rotation
            Grasp point (3,) [mm] and tool rotation (3, 3).
        """
        p, r = self.fk_function(self.check_arm_configuration(q))
        return np.asarray(p).ravel(), np.asarray(r).reshape(3, 3)

    def arm_fk_many(self, q: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Vectorised FK of one arm for ``n`` configurations.

        Parameters
        ----------
        q
            Joint angles, shape (n, 7) [rad].

        Returns
        -------
        positions, rotations
            Shapes (n, 3) [mm] and (n, 3, 3).
        """
        qs = as_array(q, (-1, JOINTS_PER_ARM), "q")
        p, r = self.mapped(self.fk_function, qs.shape[0])(qs.T)
        return np.asarray(p).T, np.asarray(r).T.reshape(-1, 3, 3)

    def tool_poses(self, q: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Both tool poses in the world frame.

        Parameters
        ----------
        q
            14 joint angles [rad].

        Returns
        -------
        positions, rotations
            Grasp points B_1, B_2, shape (2, 3) [mm], and rotations (2, 3, 3).
        """
        positions, rotations = self.tool_poses_many(as_array(q, (N_JOINTS,), "q")[None])
        return positions[0], rotations[0]

    def tool_poses_many(self, q: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Vectorised :meth:`tool_poses`: shape (n, 14) [rad] in.

        Returns
        -------
        positions, rotations
            Shapes (n, 2, 3) [mm] and (n, 2, 3, 3).
        """
        qs = as_array(q, (-1, N_JOINTS), "q")
        p1, r1, p2, r2 = self.mapped(self.poses_function, qs.shape[0])(qs.T)
        positions = np.stack([np.asarray(p1).T, np.asarray(p2).T], axis=1)
        rotations = np.stack([np.asarray(r1).T.reshape(-1, 3, 3),
                              np.asarray(r2).T.reshape(-1, 3, 3)], axis=1)
        return positions, rotations

    def twists(self, q: ArrayLike) -> FloatArray:
        """Joint twists (omega; v) in the world frame, shape (6, 14).

        Column j is the unit twist of joint j + 1 about the world origin, with
        ``v = r x omega`` [mm] for a revolute axis through ``r`` and
        ``(0; direction)`` [mm/rad] for the parallelogram joints.
        """
        return np.asarray(self.twists_function(as_array(q, (N_JOINTS,), "q")))

    def twists_many(self, q: ArrayLike) -> FloatArray:
        """Vectorised :meth:`twists`: shape (n, 14) [rad] in, (n, 6, 14) out."""
        qs = as_array(q, (-1, N_JOINTS), "q")
        out = np.asarray(self.mapped(self.twists_function, qs.shape[0])(qs.T))
        return np.ascontiguousarray(out.reshape(6, qs.shape[0], N_JOINTS).transpose(1, 0, 2))

    # ------------------------------------------------------------- closure
    def tool_targets(
        self, centres_mm: ArrayLike, rotations: ArrayLike
    ) -> tuple[FloatArray, FloatArray]:
        """Per-arm tool targets from platform poses (the closure of ``docs/model.md``).

        Parameters
        ----------
        centres_mm
            Platform centres C, shape (n, 3) [mm], world frame.
        rotations
            Platform rotations R_C, shape (n, 3, 3).

        Returns
        -------
        positions, rotations
            Tool positions B_i - A_i in each arm's base frame, shape (n, 2, 3)
            [mm], and tool rotations R_C R_G, shape (n, 2, 3, 3).
        """
        c = as_array(centres_mm, (-1, 3), "centres_mm")
        r = as_array(rotations, (c.shape[0], 3, 3), "rotations")
        grasp = c[:, None, :] + np.einsum("nij,aj->nai", r, self.grasp_offsets_mm)
        positions = grasp - self.base_positions_mm[None, :, :]
        tool = np.broadcast_to((r @ self.grasp_rotation)[:, None], (c.shape[0], 2, 3, 3))
        return positions, tool.copy()

    def platform_poses(self, q: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Platform centres reached by each arm from solved joints.

        Parameters
        ----------
        q
            Joint angles, shape (n, 14) [rad].

        Returns
        -------
        centres, rotations
            Platform centre implied by each arm, shape (n, 2, 3) [mm], and
            platform rotation R_C = R_tool R_G^T, shape (n, 2, 3, 3).
        """
        positions, tool_rotations = self.tool_poses_many(q)
        rotations = tool_rotations @ self.grasp_rotation.T
        centres = positions - np.einsum("naij,aj->nai", rotations, self.grasp_offsets_mm)
        return centres, rotations

    def link_points(self, q: ArrayLike) -> FloatArray:
        """Joint and link end points of both arms in the world frame, for drawing.

        Parameters
        ----------
        q
            14 joint angles [rad].

        Returns
        -------
        Array (2, 5, 3) [mm]: per arm the base A_i, the ends of the three
        parallelogram long sides (each of length l1 at its absolute angle
        t2, t3, t4 in the vertical plane at azimuth t1), and the grasp point
        B_i after the radial offset m.
        """
        qs = as_array(q, (N_JOINTS,), "q").reshape(N_ARMS, JOINTS_PER_ARM)
        l1, m = self.parameters.l1_mm, self.parameters.m_mm
        points = np.zeros((N_ARMS, 5, 3))
        for arm, (qa, base) in enumerate(zip(qs, self.base_positions_mm, strict=True)):
            radial = np.array([np.cos(qa[0]), np.sin(qa[0]), 0.0])
            steps = [l1 * (np.cos(t) * radial + np.array([0.0, 0.0, np.sin(t)])) for t in qa[1:4]]
            points[arm] = base + np.cumsum([np.zeros(3), *steps, m * radial], axis=0)
        return points

    # ------------------------------------------------------ configurations
    def initial_configuration(self, parallelogram_rad: float = np.pi / 6) -> FloatArray:
        """The paper's initial configuration (eq. 1-2) for both arms [rad].

        All parallelogram sides parallel (t2 = t3 = t4 = ``parallelogram_rad``)
        and the wrist axes along Z, X, Y (t5 = -pi/2, t6 = pi/2, t7 = 0). It is
        a configuration for the screw analysis; t3 > 0 lies outside the joint
        limits.
        """
        a = float(parallelogram_rad)
        arm = [0.0, a, a, a, -np.pi / 2, np.pi / 2, 0.0]
        return np.array(arm * N_ARMS)

    @cached_property
    def home_configuration(self) -> FloatArray:
        """Documented start configuration of one arm for trajectory IK [rad].

        t1 = 0, parallelogram (pi/4, -pi/6, pi/4), wrist at the default grasp
        rotation (t5 = 20 deg, t6 = 90 deg, t7 = 0): inside every joint limit.
        The default robot's grasp point is then at about (2936, 0, 1097) mm.
        """
        q = np.array([0.0, np.pi / 4, -np.pi / 6, np.pi / 4, np.deg2rad(20.0), np.pi / 2, 0.0])
        return np.asarray(
            np.clip(q, self.lower_limits_rad + 1e-6, self.upper_limits_rad - 1e-6), dtype=float
        )


def load_configuration(path: str | Path) -> FloatArray:
    """Read 14 joint angles [rad] from a JSON file ``{"q": [...]}``.

    Raises :class:`InputFileError` on a missing or malformed file (including
    angles given as strings or booleans) and :class:`InvalidInputError` on a
    wrong length or NaN.
    """
    data = read_json(path, "configuration")
    if not isinstance(data, dict) or "q" not in data:
        raise InputFileError(f"configuration file {path} needs a key 'q' with 14 angles [rad]")
    return as_array(number_array(data["q"], f"'q' in {path}", 1), (N_JOINTS,), f"'q' in {path}")


class BatchEvaluator:
    """Evaluate a CasADi function on ``n`` columns at once, with no copies.

    The function is mapped over ``n`` columns of its first input; the other
    inputs are shared by all columns. Inputs and the first output live in
    numpy buffers that CasADi reads and writes in place (``Function.buffer``),
    which avoids converting arrays to ``DM`` on every call.

    Parameters
    ----------
    function
        A function whose first input is a column and whose first output is a
        scalar per column.
    n
        Number of columns (for example the swarm size).
    """

    def __init__(self, function: ca.Function, n: int) -> None:
        shared = list(range(1, function.n_in()))
        self._mapped = function.map(f"{function.name()}_batch", "serial", n, shared, [])
        self._inputs = [np.zeros(self._mapped.nnz_in(i)) for i in range(function.n_in())]
        self._output = np.zeros(self._mapped.nnz_out(0))
        self._buffer, self._evaluate = self._mapped.buffer()
        # The SWIG typemap takes (buffer, size) from one memoryview; the stubs list both.
        for i, array in enumerate(self._inputs):
            self._buffer.set_arg(i, memoryview(array))  # type: ignore[call-arg, arg-type]
        self._buffer.set_res(0, memoryview(self._output))  # type: ignore[call-arg, arg-type]

    def __call__(self, columns: FloatArray, *shared: FloatArray) -> FloatArray:
        """Evaluate on ``columns`` (shape (n, k), one row per column) and the shared inputs."""
        self._inputs[0][:] = np.ravel(columns)  # row-major (n, k) == column-major (k, n)
        for array, value in zip(self._inputs[1:], shared, strict=True):
            array[:] = np.ravel(value)
        self._evaluate()
        return np.array(self._output, dtype=float)
