"""Inverse dynamics of one limb: the joint forces that move its links along a motion.

For every link with mass (a joint's child link, :attr:`Joint.inertia
<dualarm_opt.mechanism.joint.Joint>`), the Newton-Euler equations of the
link, projected on the motion of the joints (Kane's form of the equations of
motion)::

    tau = sum_links  Jv^T m (a_c - g)  +  Jw^T (I_w alpha + omega x I_w omega)

with ``Jv = d v_c / d qdot`` and ``Jw = d omega / d qdot`` the link's centre-
of-mass and angular Jacobians, ``a_c`` and ``alpha`` its accelerations,
``I_w = R I R^T`` its inertia about the centre of mass in the world frame and
``g`` gravity (9.80665 m/s^2 along -Z of the world; the limb's base pose is
respected). Velocities and accelerations are the exact time derivatives of
the symbolic link frames of :meth:`~dualarm_opt.mechanism.limb.Limb.frames`
(CasADi forward derivatives), so a mimic joint moves its links through the
chain rule, as the kinematics does, and fixed joints lump their links
without a special case. It gives the same forces as the recursive
Newton-Euler algorithm (the tests compare it with Pinocchio's).

Two additions ride on the links: a rigid payload fixed to the tip link
(mass, centre of mass and inertia in the tip frame), and a point mass at the
origin of each independent joint, carried by that joint's parent link (a
motor). Both are inputs of the function, so one function, built once per
limb chain, serves every scheme and payload.

Units: joint values in rad or mm (prismatic), their rates per second; forces
in N m for a revolute joint and N for a prismatic one.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray, as_array
from dualarm_opt.compiled import compiled
from dualarm_opt.mechanism.limb import Limb
from dualarm_opt.units import GRAVITY_M_S2, MM_PER_M


@dataclass(frozen=True)
class Body:
    """One rigid body, in SI units, as symbolic world quantities (of a limb or a tree)."""

    mass_kg: ca.SX
    position_m: ca.SX  # centre of mass (3,)
    rotation: ca.SX  # body frame (3, 3)
    inertia_kg_m2: ca.SX  # about the centre of mass, body axes (3, 3)


def _vee(skew: ca.SX) -> ca.SX:
    return ca.vertcat(skew[2, 1], skew[0, 2], skew[1, 0])


def _link_bodies(limb: Limb, frames: list[ca.SX]) -> list[Body]:
    """The links with mass, each with its centre of mass and inertia from the limb's data."""
    bodies = []
    for joint, frame in zip(limb.joints, frames[1:], strict=True):
        inertia = joint.inertia
        if inertia is None or inertia.is_zero:
            continue
        rotation = frame[:3, :3]
        com = (frame[:3, 3] + rotation @ ca.DM(inertia.com_mm)) / MM_PER_M
        bodies.append(Body(ca.SX(inertia.mass_kg), com, rotation,
                            ca.SX(ca.DM(np.asarray(inertia.inertia_kg_m2, dtype=float)))))
    return bodies


def _extra_bodies(limb: Limb, frames: list[ca.SX], payload: ca.SX,
                  motors: ca.SX) -> list[Body]:
    """The payload on the tip link and a motor point mass at each independent joint's origin.

    ``payload`` holds mass [kg], centre of mass in the tip frame [mm] (3) and
    the inertia about it in the tip frame [kg m^2] (9, row by row);
    ``motors`` one mass [kg] per independent joint.
    """
    tip = frames[-1]
    bodies = [Body(payload[0], (tip[:3, 3] + tip[:3, :3] @ payload[1:4]) / MM_PER_M,
                    tip[:3, :3], ca.reshape(payload[4:13], 3, 3).T)]
    independent = [k for k, joint in enumerate(limb.joints) if joint.independent]
    for column, k in enumerate(independent):
        parent = frames[k]  # the joint's origin is fixed to its parent link
        origin = parent @ ca.DM(limb.joints[k].origin)
        bodies.append(Body(motors[column], origin[:3, 3] / MM_PER_M, parent[:3, :3],
                            ca.SX.zeros(3, 3)))
    return bodies


def generalised_forces(bodies: list[Body], q: ca.SX, qd: ca.SX, qdd: ca.SX) -> ca.SX:
    """Kane's form: every body's Newton-Euler wrench projected on the joint rates."""
    gravity = ca.DM([0.0, 0.0, -GRAVITY_M_S2])
    tau = ca.SX.zeros(q.shape[0])
    for body in bodies:
        velocity = ca.jtimes(body.position_m, q, qd)
        acceleration = ca.jtimes(velocity, q, qd) + ca.jtimes(body.position_m, q, qdd)
        r_dot = ca.reshape(ca.jtimes(ca.vec(body.rotation), q, qd), 3, 3)
        omega = _vee(r_dot @ body.rotation.T)
        alpha = ca.jtimes(omega, q, qd) + ca.jtimes(omega, qd, qdd)
        inertia = body.rotation @ body.inertia_kg_m2 @ body.rotation.T
        force = body.mass_kg * (acceleration - gravity)
        moment = inertia @ alpha + ca.cross(omega, inertia @ omega)
        tau += ca.jacobian(velocity, qd).T @ force + ca.jacobian(omega, qd).T @ moment
    return tau


def limb_dynamics_function(limb: Limb) -> ca.Function:
    """``(q, qd, qdd, payload (13), motors (n)) -> tau (n)`` of one limb, in the world frame.

    ``q`` in rad or mm, ``qd`` and ``qdd`` their first and second time
    derivatives; ``payload`` and ``motors`` as in ``_extra_bodies``;
    ``tau`` in N m or N. Symbolic in SX, so it can be mapped and compiled.
    """
    n = limb.n_independent
    scale = np.where(limb.prismatic, MM_PER_M, 1.0)  # native units per SI unit
    q_si, qd_si, qdd_si = (ca.SX.sym(name, n) for name in ("q", "qd", "qdd"))
    payload, motors = ca.SX.sym("payload", 13), ca.SX.sym("motors", n)
    frames = limb.frames(q_si * ca.DM(scale))
    bodies = _link_bodies(limb, frames) + _extra_bodies(limb, frames, payload, motors)
    tau = generalised_forces(bodies, q_si, qd_si, qdd_si)
    q, qd, qdd = (ca.SX.sym(name, n) for name in ("q_native", "qd_native", "qdd_native"))
    inner = ca.Function("limb_rnea_si", [q_si, qd_si, qdd_si, payload, motors], [tau])
    native = inner(q / ca.DM(scale), qd / ca.DM(scale), qdd / ca.DM(scale), payload, motors)
    return ca.Function(f"{limb.name}_inverse_dynamics", [q, qd, qdd, payload, motors], [native],
                       ["q", "qd", "qdd", "payload", "motors"], ["tau"])


class LimbDynamics:
    """One limb's inverse dynamics, built (and compiled where a C compiler is) once.

    Call :meth:`forces` with whole paths: the function is mapped over the points.
    """

    def __init__(self, limb: Limb) -> None:
        self.limb = limb
        kernel = limb_dynamics_function(limb)
        machine_code = compiled(kernel)
        #: Whether the function runs compiled C rather than CasADi's interpreter.
        self.compiled = machine_code is not None
        self.function = kernel if machine_code is None else machine_code
        self._mapped: dict[int, ca.Function] = {}

    def forces(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike, *,
               payload: ArrayLike | None = None, motors_kg: ArrayLike | None = None) -> FloatArray:
        """Joint forces (m, n) [N m or N] at m points of (q, qd, qdd), each (m, n).

        ``payload`` is (13,): mass [kg], centre of mass in the tip frame [mm]
        and inertia about it [kg m^2] (row by row); ``motors_kg`` (n,) the
        motor mass at each independent joint's origin. Both default to none.
        """
        n = self.limb.n_independent
        q_ = as_array(q, (-1, n), "q")
        m = q_.shape[0]
        qd_, qdd_ = as_array(qd, (m, n), "qd"), as_array(qdd, (m, n), "qdd")
        extra = np.zeros(13) if payload is None else as_array(payload, (13,), "payload")
        motors = np.zeros(n) if motors_kg is None else as_array(motors_kg, (n,), "motors_kg")
        if m not in self._mapped:
            self._mapped[m] = self.function.map(m)
        out = self._mapped[m](q_.T, qd_.T, qdd_.T, extra, motors)
        forces: FloatArray = np.asarray(out, dtype=float).T.reshape(m, n)
        return forces
