"""The paper robot's closed-form model, kept in the tests as the independent reference.

The package builds the paper's robot as data (``dualarm_opt.paper.robot``:
joints, mimic parallelograms, one chain-of-transforms FK). This file writes
the closed form of ``docs/model.md`` by hand instead::

    p = (r c1, r s1, h),  r = l1 (c2 + c3 + c4) + m,  h = l1 (s2 + s3 + s4),
    R = Rz(t1 + t5) Ry(-t6) Rz(t7)

and derives the twists from it, so the tests can check the package against
a model built another way. Units: mm, rad.
"""

from __future__ import annotations

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike
from scipy.spatial.transform import Rotation

from dualarm_opt.arrays import FloatArray, as_array
from dualarm_opt.kinematics import MappedFunctions, angular_jacobian, rows
from dualarm_opt.paper.robot import RobotParameters

JOINTS_PER_ARM = 7
N_ARMS = 2
N_JOINTS = JOINTS_PER_ARM * N_ARMS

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


class DualArmRobot:
    """The closed-chain dual-arm robot of ``docs/model.md``, compiled once into CasADi.

    Parameters
    ----------
    parameters
        Geometry and limits; the defaults are those of ``docs/model.md``.

    Examples
    --------
    >>> robot = DualArmRobot()
    >>> robot.twists(np.zeros(14)).shape
    (6, 14)
    """

    def __init__(self, parameters: RobotParameters | None = None) -> None:
        self.parameters = parameters if parameters is not None else RobotParameters()
        self.lower_limits = np.asarray(self.parameters.lower_limits_rad, dtype=float)
        self.upper_limits = np.asarray(self.parameters.upper_limits_rad, dtype=float)
        self.grasp_rotation = np.asarray(self.parameters.grasp_rotation, dtype=float)
        p = self.parameters
        #: Base points A_1, A_2 in the world frame [mm], shape (2, 3).
        self.base_positions_mm = np.array([[0.0, p.l3_mm, 0.0], [0.0, -p.l3_mm, 0.0]])
        #: Grasp offsets of B_1, B_2 from the platform centre, platform frame [mm].
        self.grasp_offsets_mm = np.array([[0.0, p.l2_mm, 0.0], [0.0, -p.l2_mm, 0.0]])
        #: No prismatic joint: all seven are revolute.
        self.prismatic = np.zeros(JOINTS_PER_ARM, dtype=bool)
        self._build()
        #: Mapped forms of the functions, built once per size.
        self.mapped = MappedFunctions()

    @property
    def n_joints(self) -> int:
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
        """Vectorised FK of one arm: shape (n, 7) [rad] in, (n, 3) [mm] and (n, 3, 3) out."""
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


def stewart_closed_configuration(stewart, centre_mm, rotation) -> np.ndarray:
    """Closed-form IK of the 6-UPS platform (independent of the library's model)."""
    q = []
    for limb in stewart.limbs:
        frame, base = limb.base[:3, :3], limb.base[:3, 3]
        leg = frame.T @ (centre_mm + rotation @ limb.grasp[:3, 3] - base)
        length = np.linalg.norm(leg)
        b = np.arcsin(leg[0] / length)
        a = np.arctan2(-leg[1], leg[2])
        universal = Rotation.from_euler("XY", [a, b]).as_matrix()
        wanted = universal.T @ frame.T @ rotation @ limb.grasp[:3, :3]
        q += [a, b, length, *Rotation.from_matrix(wanted).as_euler("XYZ")]
    return np.array(q)
