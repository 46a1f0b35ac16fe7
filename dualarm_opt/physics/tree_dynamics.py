"""Statics and dynamics of a tree with loops: the motors' forces along a path, with a payload.

The tree's joint forces ``tau`` that move every link with its inertial (the
URDF's ``<inertial>``, :class:`~dualarm_opt.mechanism.inertia.LinkInertia`)
along ``(q, qd, qdd)`` under gravity, with a rigid payload fixed to the
first output frame, come from Kane's form of the Newton-Euler equations,
as a limb's do (:func:`~dualarm_opt.physics.limb_dynamics.generalised_forces`),
on the tree's symbolic link poses. The loops close through constraint
forces ``lambda``; the motors of a scheme A supply the rest:

    S_A tau_A + K^T lambda = tau,

with ``K`` the closure matrix in SI units and ``S_A`` the columns of the
identity at the actuated joints. Solved by least squares per point
(:func:`actuator_forces`), the same projection as the limbs' statics
(``N_A^T tau_A = N^T tau`` with N the closure's null space); where the
scheme leaves idle motions unactuated (``output`` mode) the residual of
the solve is the imbalance of those motions, reported: an idle joint carries
no load only if the motion's generalised forces vanish along it.

A scheme's motors (:class:`~dualarm_opt.physics.dynamics.Motors`, as the
limbs' dynamics take them) add a point mass at each actuated joint's origin,
carried by the joint's parent link, and a revolute motor's reflected rotor
inertia ``J`` adds ``J qdd`` to its joint's force
(:meth:`TreeDynamics.scheme_forces`).

Units: joint values in rad or mm (prismatic), rates per second; forces in
N m for a revolute joint and N for a prismatic one; the payload's mass in
kg, its centre of mass in mm in the output frame, its inertia in kg m^2.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray, as_array
from dualarm_opt.mechanism.tree import TreeMechanism
from dualarm_opt.mechanism.tree.symbolic import link_poses
from dualarm_opt.physics.dynamics import Motors
from dualarm_opt.physics.limb_dynamics import Body, generalised_forces
from dualarm_opt.units import MM_PER_M


@dataclass(frozen=True)
class TreeLoads:
    """A scheme's motor forces along a path, and what the solve leaves.

    Attributes
    ----------
    actuated
        The actuated joints, 0-based.
    forces
        Each motor's force at every point (m, k) [N m, or N for a prismatic joint].
    imbalance
        At every point (m,), the norm of ``tau - S_A tau_A - K^T lambda`` over
        that of ``tau`` (dimensionless): 0 where the motors and the loops
        hold every motion, more where idle motions carry load.
    """

    actuated: tuple[int, ...]
    forces: FloatArray
    imbalance: FloatArray

    @property
    def peak(self) -> FloatArray:
        """Each motor's largest force magnitude along the path (k,)."""
        return np.asarray(np.abs(self.forces).max(axis=0))

    @property
    def rms(self) -> FloatArray:
        """Each motor's root-mean-square force along the path (k,)."""
        return np.asarray(np.sqrt(np.mean(self.forces**2, axis=0)))


def _link_bodies(tree: TreeMechanism, poses: dict[str, ca.SX]) -> list[Body]:
    """Every link with mass, its centre of mass [m] and inertia from the URDF."""
    bodies = []
    for tj in tree.tree_joints:
        inertia = tj.joint.inertia
        if inertia is None or inertia.is_zero:
            continue
        frame = poses[tj.child]
        rotation = frame[:3, :3]
        com = (frame[:3, 3] + rotation @ ca.DM(inertia.com_mm)) / MM_PER_M
        bodies.append(Body(ca.SX(inertia.mass_kg), com, rotation,
                           ca.SX(ca.DM(np.asarray(inertia.inertia_kg_m2, dtype=float)))))
    return bodies


def _payload_body(tree: TreeMechanism, poses: dict[str, ca.SX], payload: ca.SX) -> list[Body]:
    """The payload on the first output frame (none without an output frame)."""
    if not tree.output_frames:
        return []
    frame = tree.frame(tree.output_frames[0])
    pose = poses[frame.link] @ ca.DM(frame.offset)
    return [Body(payload[0], (pose[:3, 3] + pose[:3, :3] @ payload[1:4]) / MM_PER_M,
                 pose[:3, :3], ca.reshape(payload[4:13], 3, 3).T)]


def _motor_bodies(tree: TreeMechanism, poses: dict[str, ca.SX], masses: ca.SX) -> list[Body]:
    """A point mass ``masses[j]`` [kg] at every independent joint j's origin, on its parent."""
    bodies, index = [], 0
    for tj in tree.tree_joints:
        if not tj.joint.independent:
            continue
        frame = poses[tj.parent] @ ca.DM(tj.joint.origin)
        bodies.append(Body(masses[index], frame[:3, 3] / MM_PER_M, frame[:3, :3],
                           ca.SX.zeros(3, 3)))
        index += 1
    return bodies


def tree_dynamics_function(tree: TreeMechanism) -> ca.Function:
    """``(q, qd, qdd, payload (13), motor masses (n) [kg]) -> tau (n)``, in native units."""
    n = tree.n_joints
    scale = np.where(tree.prismatic, MM_PER_M, 1.0)  # native units per SI unit
    q_si, qd_si, qdd_si = (ca.SX.sym(name, n) for name in ("q", "qd", "qdd"))
    payload, masses = ca.SX.sym("payload", 13), ca.SX.sym("motor_masses", n)
    poses = link_poses(tree, q_si * ca.DM(scale))
    bodies = (_link_bodies(tree, poses) + _payload_body(tree, poses, payload)
              + _motor_bodies(tree, poses, masses))
    tau = generalised_forces(bodies, q_si, qd_si, qdd_si)
    inner = ca.Function("tree_rnea_si", [q_si, qd_si, qdd_si, payload, masses], [tau])
    q, qd, qdd = (ca.SX.sym(name, n) for name in ("q_native", "qd_native", "qdd_native"))
    native = inner(q / ca.DM(scale), qd / ca.DM(scale), qdd / ca.DM(scale), payload, masses)
    return ca.Function("tree_inverse_dynamics", [q, qd, qdd, payload, masses], [native],
                       ["q", "qd", "qdd", "payload", "motor_masses"], ["tau"])


class TreeDynamics:
    """A tree's inverse dynamics, built once; :meth:`joint_forces` maps it over a path."""

    def __init__(self, tree: TreeMechanism) -> None:
        self.tree = tree
        self.function = tree_dynamics_function(tree)

    def joint_forces(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike,
                     payload: ArrayLike | None = None,
                     motor_masses_kg: ArrayLike | None = None) -> FloatArray:
        """The tree's joint forces (m, n) [N m or N] at m points of (q, qd, qdd), each (m, n).

        ``payload`` (13,): mass [kg], centre of mass in the first output frame
        [mm] and inertia about it [kg m^2] (row by row); default none.
        ``motor_masses_kg`` (n,): a point mass at each joint's origin, on its
        parent link; default none.
        """
        n = self.tree.n_joints
        q_ = as_array(q, (-1, n), "q")
        m = q_.shape[0]
        qd_, qdd_ = as_array(qd, (m, n), "qd"), as_array(qdd, (m, n), "qdd")
        extra = np.zeros(13) if payload is None else as_array(payload, (13,), "payload")
        masses = (np.zeros(n) if motor_masses_kg is None
                  else as_array(motor_masses_kg, (n,), "motor_masses_kg"))
        out = self.function.map(m)(q_.T, qd_.T, qdd_.T, extra, masses)
        forces: FloatArray = np.asarray(out, dtype=float).T.reshape(m, n)
        return forces

    def scheme_forces(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike,
                      payload: ArrayLike | None, actuated: Sequence[int],
                      motors: Motors) -> FloatArray:
        """The joint forces (m, n) with the motors on ``actuated`` (module docstring)."""
        n = self.tree.n_joints
        chosen = list(actuated)
        masses = np.zeros(n)
        masses[chosen] = motors.mass_kg
        forces = self.joint_forces(q, qd, qdd, payload, masses if motors.mass_kg else None)
        if motors.rotor_inertia_kg_m2:
            revolute = [j for j in chosen if not self.tree.prismatic[j]]
            forces[:, revolute] += motors.rotor_inertia_kg_m2 * as_array(
                qdd, forces.shape, "qdd")[:, revolute]
        return forces


def closure_matrices_si(tree: TreeMechanism, q: ArrayLike) -> FloatArray:
    """The closure matrix in SI units at every point (m, rows, n), for :func:`actuator_forces`."""
    qs = as_array(q, (-1, tree.n_joints), "q")
    return np.array([tree.scaled_closure_matrix(qi, length_mm=MM_PER_M) for qi in qs])


def actuator_forces(tree: TreeMechanism, actuated: Sequence[int], q: ArrayLike,
                    joint_forces: ArrayLike, closures: FloatArray | None = None) -> TreeLoads:
    """The motors' forces of a scheme at every point (module docstring).

    ``q`` (m, n) closed configurations [rad or mm]; ``joint_forces`` (m, n)
    the tree's [N m or N] (:meth:`TreeDynamics.joint_forces`); ``closures``
    the points' :func:`closure_matrices_si`, if several schemes share them.
    """
    qs = as_array(q, (-1, tree.n_joints), "q")
    taus = as_array(joint_forces, qs.shape, "joint_forces")
    matrices = closure_matrices_si(tree, qs) if closures is None else closures
    chosen = list(actuated)
    forces, imbalance = [], []
    for k_si, tau in zip(matrices, taus, strict=True):
        select = np.zeros((tree.n_joints, len(chosen)))
        select[chosen, np.arange(len(chosen))] = 1.0
        system = np.hstack([select, k_si.T])
        solution, *_ = np.linalg.lstsq(system, tau, rcond=1e-12)
        forces.append(solution[:len(chosen)])
        scale = max(float(np.linalg.norm(tau)), 1e-300)
        imbalance.append(float(np.linalg.norm(system @ solution - tau)) / scale)
    return TreeLoads(tuple(chosen), np.array(forces), np.array(imbalance))
