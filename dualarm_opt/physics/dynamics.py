"""Closed-chain inverse dynamics: the forces of a scheme's actuators along a timed path.

Every limb's open-chain inverse dynamics (:mod:`~dualarm_opt.physics.limb_dynamics`)
gives the forces ``tau`` of all joints of the tree, for the joint values,
rates and accelerations the closed chain takes; the payload rides on the
first limb's tip link (its extra wrench, if any, acts on the platform as in
the statics), and a motor of mass ``M`` sits at the origin of every
actuated joint, carried by its parent link. A valid scheme actuates the
chain without redundancy, so its actuator forces are unique: by the
principle of virtual power, over every motion the closure allows
(``qdot_P = H qdot_A``, the passive rates per actuated rate of the loop
closure, as in :mod:`~dualarm_opt.physics.statics`)::

    tau_A = tau_tree[A] + H^T tau_tree[P] + J_rotor qddot_A

in SI units (N m, or N for a prismatic actuator; ``H`` taken between SI
rates), with ``J_rotor`` the reflected rotor inertia of every revolute
actuator. With massless links, no motion and no rotors this is the static
load of :func:`~dualarm_opt.physics.statics.scheme_statics` (a test checks
it). The joint rates and accelerations are taken at the path points
themselves (:func:`path_rates`).
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray, as_array
from dualarm_opt.checks import positive_float
from dualarm_opt.exceptions import InvalidInputError, MasslessLimbWarning
from dualarm_opt.mechanism import Mechanism
from dualarm_opt.mechanism.limb import Limb
from dualarm_opt.physics.limb_dynamics import LimbDynamics
from dualarm_opt.physics.statics import Payload, holding_loads, platform_jacobians
from dualarm_opt.schemes import DEFAULT_RTOL, InputScheme, scheme_joint_sets
from dualarm_opt.units import MM_PER_M


@dataclass(frozen=True)
class Motors:
    """The motors a scheme puts on the mechanism.

    Attributes
    ----------
    mass_kg
        Point mass at the origin of every actuated joint, carried by the
        joint's parent link [kg].
    rotor_inertia_kg_m2
        Reflected rotor inertia about the axis of every revolute actuator
        [kg m^2]: its force gains ``J`` times the joint's acceleration.
    """

    mass_kg: float = 0.0
    rotor_inertia_kg_m2: float = 0.0

    def __post_init__(self) -> None:
        """Both finite and >= 0."""
        positive_float("motor mass_kg", self.mass_kg, allow_zero=True)
        positive_float("rotor_inertia_kg_m2", self.rotor_inertia_kg_m2, allow_zero=True)


@dataclass(frozen=True)
class SchemeDynamics:
    """A scheme's actuator forces and rates along a timed path (n points, n_A actuators).

    Attributes
    ----------
    scheme
        The scheme.
    times_s
        The points' times (n,) [s].
    torques
        Actuator forces (n, n_A) [N m], or [N] for a prismatic actuator.
    speeds
        Actuator rates (n, n_A) [rad/s], or [m/s].
    """

    scheme: InputScheme
    times_s: FloatArray
    torques: FloatArray
    speeds: FloatArray

    @property
    def power(self) -> FloatArray:
        """Mechanical power of each actuator (n, n_A) [W]."""
        return np.asarray(self.torques * self.speeds)

    @property
    def peak_torque(self) -> float:
        """The largest ``|tau|`` over actuators and points [N m] or [N]."""
        return float(np.abs(self.torques).max())

    @property
    def rms_torques(self) -> FloatArray:
        """Per actuator, the root mean square of its force over the path's time (n_A,)."""
        return np.sqrt(_time_mean(self.torques**2, self.times_s))

    @property
    def rms_torque(self) -> float:
        """The largest RMS force over the actuators [N m] or [N]."""
        return float(self.rms_torques.max())

    @property
    def peak_power(self) -> float:
        """The largest summed ``|tau_i qdot_i|`` over the points [W]."""
        return float(np.abs(self.power).sum(axis=1).max())

    @property
    def energy_j(self) -> float:
        """The positive mechanical work of all actuators over the path [J] (trapezoid rule)."""
        positive = np.clip(self.power, 0.0, None).sum(axis=1)
        return float(np.sum(0.5 * (positive[1:] + positive[:-1]) * np.diff(self.times_s)))


def _time_mean(values: FloatArray, times_s: FloatArray) -> FloatArray:
    """The mean over time of each column (trapezoid rule)."""
    dt = np.diff(times_s)
    integral = (0.5 * (values[1:] + values[:-1]) * dt[:, None]).sum(axis=0)
    return np.asarray(integral / (times_s[-1] - times_s[0]))


def _weights(nodes: FloatArray, at: float, order: int) -> FloatArray:
    """Finite-difference weights of the ``order``-th derivative at ``at`` on ``nodes``.

    Exact for polynomials of degree ``len(nodes) - 1`` (Lagrange interpolation).
    """
    k = len(nodes)
    powers = (nodes[None, :] - at) ** np.arange(k)[:, None]  # Vandermonde rows: x^i
    rhs = np.zeros(k)
    rhs[order] = float(np.prod(np.arange(1, order + 1)))
    return np.asarray(np.linalg.solve(powers, rhs))


def path_rates(q: ArrayLike, times_s: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """Joint rates and accelerations at the path points, second-order finite differences.

    Inside, the three-point central formulas on the points before and after;
    at the two ends, the one-sided ones on three points (rates) and four
    points (accelerations), all second order, for any spacing of the times.
    ``q`` is (n, N) [rad] or [mm]; returns ``qdot`` and ``qddot`` (n, N) per
    second and per second squared. Needs at least 4 points.
    """
    times = as_array(times_s, (-1,), "times_s")
    n = times.shape[0]
    values = as_array(q, (n, -1), "q")
    if n < 4:
        raise InvalidInputError(f"dynamics needs at least 4 path points, got {n}")
    if np.any(np.diff(times) <= 0):
        raise InvalidInputError("the path's times must increase strictly")
    rates, accelerations = np.empty_like(values), np.empty_like(values)
    for i in range(n):
        first = range(i - 1, i + 2) if 0 < i < n - 1 else (range(0, 3) if i == 0
                                                            else range(n - 3, n))
        second = range(i - 1, i + 2) if 0 < i < n - 1 else (range(0, 4) if i == 0
                                                             else range(n - 4, n))
        rates[i] = _weights(times[list(first)], times[i], 1) @ values[list(first)]
        accelerations[i] = _weights(times[list(second)], times[i], 2) @ values[list(second)]
    return rates, accelerations


def _payload_on_tip(payload: Payload, limb: Limb) -> FloatArray:
    """The payload as the first limb's tip-link body: mass, centre [mm], inertia (13,)."""
    grasp = np.asarray(limb.grasp)  # tip pose in the platform frame
    rotation = grasp[:3, :3]
    com_tip = rotation.T @ (np.asarray(payload.com_mm) - grasp[:3, 3])
    inertia = np.asarray(payload.inertia_kg_m2)
    return np.concatenate([[payload.mass_kg], com_tip, (rotation.T @ inertia @ rotation).ravel()])


class ChainDynamics:
    """Inverse dynamics of every limb of a mechanism, built once, for many schemes and paths."""

    def __init__(self, mechanism: Mechanism) -> None:
        self.mechanism = mechanism
        self.limbs = [LimbDynamics(limb) for limb in mechanism.limbs]
        massless = [limb.name for limb in mechanism.limbs if not limb.has_inertia]
        if massless:
            warnings.warn(f"mechanism {mechanism.name}: limb(s) {', '.join(massless)} have no "
                          "link masses (no <inertial> in their URDF?): their forces hold only "
                          "the payload, the motors and the rotors",
                          MasslessLimbWarning, stacklevel=2)
        #: Native units per SI unit of every joint (1000 for a prismatic one).
        self.scale = np.where(mechanism.prismatic, MM_PER_M, 1.0)

    def tree_forces(self, q: FloatArray, qd: FloatArray, qdd: FloatArray,
                    payload: Payload) -> tuple[FloatArray, FloatArray]:
        """Every joint's open-tree force (n, N), and its change per kg of motor at each joint.

        The second array (n, N, N) holds, for a motor of 1 kg at joint j's
        origin (index 2), every joint's extra force (index 1): forces are
        linear in each body's mass.
        """
        n, total = q.shape
        forces, per_motor = np.zeros((n, total)), np.zeros((n, total, total))
        for k, (limb, cols) in enumerate(zip(self.limbs, self.mechanism.limb_slices,
                                             strict=True)):
            extra = _payload_on_tip(payload, limb.limb) if k == 0 else None
            args = (q[:, cols], qd[:, cols], qdd[:, cols])
            base = limb.forces(*args, payload=extra)
            forces[:, cols] = base
            for j, column in enumerate(range(total)[cols]):
                unit = np.zeros(limb.limb.n_independent)
                unit[j] = 1.0
                per_motor[:, cols, column] = limb.forces(*args, payload=extra,
                                                         motors_kg=unit) - base
        return forces, per_motor

    def scheme_dynamics(self, schemes: Sequence[InputScheme], q: ArrayLike, times_s: ArrayLike,
                        payload: Payload | None = None, motors: Motors | None = None,
                        *, rtol: float = DEFAULT_RTOL) -> list[SchemeDynamics]:
        """Each scheme's actuator forces and rates along the path ``q`` (n, N) at ``times_s``.

        Infinite forces where a scheme is singular (its passive rates undefined).
        """
        mechanism = self.mechanism
        qs = as_array(q, (-1, mechanism.n_joints), "q")
        times = as_array(times_s, (qs.shape[0],), "times_s")
        payload, motors = payload or Payload(), motors or Motors()
        qd, qdd = path_rates(qs, times)
        centres, rotations = mechanism.platform_poses(qs)
        actuated, passive = scheme_joint_sets(mechanism, schemes)
        g, margin, rates_p = platform_jacobians(mechanism, qs, centres[:, 0], actuated, passive,
                                                rtol)
        extra = holding_loads(g, mechanism.prismatic[actuated], Payload(wrench=payload.wrench),
                              centres[:, 0], rotations[:, 0])  # the extra wrench, if any
        tree, per_motor = self.tree_forces(qs, qd, qdd, payload)
        si = 1.0 / self.scale
        out = []
        for i, scheme in enumerate(schemes):
            a, p = actuated[i], passive[i]
            h = rates_p[:, i] * (si[p][:, None] / si[a][None, :])  # SI passive per SI actuated
            forces = tree + motors.mass_kg * per_motor[:, :, a].sum(axis=2)
            tau = forces[:, a] + np.einsum("npa,np->na", h, forces[:, p]) + extra[:, i]
            rotor = np.where(mechanism.prismatic[a], 0.0, motors.rotor_inertia_kg_m2)
            tau = tau + rotor * qdd[:, a] * si[a]
            tau = np.where((margin[:, i] <= rtol)[:, None], np.inf, tau)
            out.append(SchemeDynamics(scheme, times, tau, qd[:, a] * si[a]))
        return out
