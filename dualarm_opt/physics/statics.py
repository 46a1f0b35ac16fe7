"""Actuator loads, transmission and actuation-singularity margin of schemes along a path.

For a scheme with actuated joints A and passive joints P at a configuration
q, the loop closure ``K q_dot = 0`` gives the passive rates
``q_dot_P = -K_P^-1 K_A q_dot_A``: ``K_P`` is square and invertible for a valid
scheme. The **actuation Jacobian** ``G_A`` (6 x n_A, n_A the number of
actuated joints) maps the actuated rates
to the platform twist, through limb 1: ``t = J_1 q_dot_1``. For a wrench
``w`` on the platform, virtual work with frictionless passive joints gives
the unique actuator loads ``tau_A = -G_A^T w``.

Units (SI for the statics): twists ``t = (omega [rad/s]; v [m/s])`` about the
platform centre at each point (so that margins and transmission do not
depend on where the world origin is), wrenches in the same order
``w = (moment about the platform centre [N m]; force [N])`` so that the power
is ``w . t`` [W]; actuator loads in
N m (revolute) or N (prismatic), actuated rates in rad/s or m/s.
Everything is computed for all schemes and points at once (batched
solves and SVDs, no Python loop over points).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray, as_array
from dualarm_opt.checks import is_real
from dualarm_opt.exceptions import InvalidInputError, InvalidParameterError
from dualarm_opt.kinematics import twist_scaling
from dualarm_opt.mechanism import Mechanism
from dualarm_opt.mechanism.inertia import MAX_MASS_KG, LinkInertia
from dualarm_opt.physics.actuator_kinds import (
    BoolArray,
    actuator_kinds,
    peak_of_kind,
    rms_of_kind,
)
from dualarm_opt.physics.motion import joint_motion
from dualarm_opt.schemes import (
    DEFAULT_RTOL,
    InputScheme,
    conditioning,
    scale_twists,
    scheme_joint_sets,
    shift_twists,
)
from dualarm_opt.trajectory import Trajectory
from dualarm_opt.units import GRAVITY_M_S2, MM_PER_M

#: Bounds of a payload: 1,000 t, its centre of mass within 1 km of the platform
#: centre, an extra wrench within 1e10 N and N m. Beyond them the loads overflow
#: (1e308 kg gave NaN loads); such values are unit mistakes.
MAX_PAYLOAD_KG = MAX_MASS_KG
MAX_PAYLOAD_COM_MM = 1e6
MAX_PAYLOAD_WRENCH = 1e10


@dataclass(frozen=True)
class Payload:
    """What the platform carries.

    Attributes
    ----------
    mass_kg
        Mass of the payload [kg]; its weight acts along -Z of the world.
    com_mm
        Its centre of mass in the platform frame [mm].
    wrench
        An extra external wrench on the platform, world frame, acting at the
        platform centre: force [N] then moment [N m] (6 values).
    inertia_kg_m2
        Its inertia about its centre of mass in the platform frame [kg m^2],
        3 x 3 (default zero: a point mass); only the dynamics uses it.
    """

    mass_kg: float = 0.0
    com_mm: tuple[float, float, float] = (0.0, 0.0, 0.0)
    wrench: tuple[float, ...] = field(default=(0.0,) * 6)
    inertia_kg_m2: tuple[tuple[float, ...], ...] = field(default=((0.0,) * 3,) * 3)

    def __post_init__(self) -> None:
        """Check a mass in [0, :data:`MAX_PAYLOAD_KG`], 3 COM coordinates and 6 wrench values."""
        if not (is_real(self.mass_kg) and 0 <= self.mass_kg <= MAX_PAYLOAD_KG):
            raise InvalidParameterError(
                f"mass_kg must be a mass from 0 to {MAX_PAYLOAD_KG:g} kg, got {self.mass_kg!r}")
        for name, size, bound, unit in (("com_mm", 3, MAX_PAYLOAD_COM_MM, "mm"),
                                        ("wrench", 6, MAX_PAYLOAD_WRENCH, "N or N m")):
            values = getattr(self, name)
            try:
                array = as_array(values, (size,), name)
            except InvalidInputError as exc:
                raise InvalidParameterError(str(exc)) from exc
            if np.abs(array).max() > bound:
                raise InvalidParameterError(f"{name} values must lie within {bound:g} {unit} "
                                            f"of 0, got {values!r}")
            object.__setattr__(self, name, tuple(array.tolist()))
        object.__setattr__(self, "mass_kg", float(self.mass_kg))
        body = LinkInertia(self.mass_kg, self.com_mm, self.inertia_kg_m2)  # checks the tensor
        object.__setattr__(self, "inertia_kg_m2", body.inertia_kg_m2)

    @property
    def is_zero(self) -> bool:
        """Whether the payload loads nothing: no mass and no extra wrench."""
        return self.mass_kg == 0 and not any(self.wrench)

    def wrenches(self, centres_mm: FloatArray, rotations: FloatArray) -> FloatArray:
        """The wrench on the platform at each pose, (moment about the world origin; force), (n, 6).

        ``centres_mm`` (n, 3) and ``rotations`` (n, 3, 3) are the platform poses.
        """
        weight = np.array([0.0, 0.0, -self.mass_kg * GRAVITY_M_S2])
        com = (centres_mm + rotations @ np.asarray(self.com_mm)) / MM_PER_M  # [m], world
        extra_force, extra_moment = np.asarray(self.wrench[:3]), np.asarray(self.wrench[3:])
        force = weight + extra_force
        moment = (np.cross(com, weight) + extra_moment
                  + np.cross(centres_mm / MM_PER_M, extra_force))
        return np.concatenate([moment, np.broadcast_to(force, moment.shape)], axis=1)


@dataclass(frozen=True)
class SchemeStatics:
    """One scheme's statics along a path of n configurations.

    Attributes
    ----------
    scheme
        The scheme.
    torques
        Actuator loads (n, n_A), in the order of ``scheme.joints`` [N m] or
        [N]; infinite where the scheme is singular.
    singularity_margin
        Per point, the smallest scaled singular value of K_P over the largest
        of K (the enumeration's conditioning), (n,).
    transmission
        Per point, the smallest singular value of the scaled G_A (linear rows
        over the characteristic length, prismatic columns times it), (n,);
        0 where the scheme is singular.
    transmission_condition
        Per point, the largest over the smallest singular value of the scaled
        G_A, (n,); infinite where singular.
    speeds
        The actuated rates (n, n_A) [rad/s] or [m/s], when joint rates were
        given.
    prismatic
        Per actuator, whether it is prismatic (n_A,); None: every actuator
        is revolute.

    A peak or an RMS is taken over the actuators of one kind
    (:mod:`~dualarm_opt.physics.actuator_kinds`): ``peak_torque`` [N m] over
    the revolute ones, ``peak_force`` [N] over the prismatic ones, 0 for a
    scheme without an actuator of the kind.
    """

    scheme: InputScheme
    torques: FloatArray
    singularity_margin: FloatArray
    transmission: FloatArray
    transmission_condition: FloatArray
    speeds: FloatArray | None = None
    prismatic: BoolArray | None = None

    @property
    def kinds(self) -> BoolArray:
        """Per actuator, whether it is prismatic (n_A,)."""
        return actuator_kinds(self.prismatic, self.torques.shape[1])

    @property
    def peak_torque(self) -> float:
        """The largest ``|tau_i|`` over the revolute actuators and the points [N m]."""
        return peak_of_kind(self.torques, self.kinds, False)

    @property
    def peak_force(self) -> float:
        """The largest ``|f_i|`` over the prismatic actuators and the points [N]."""
        return peak_of_kind(self.torques, self.kinds, True)

    @property
    def peak_torque_per_actuator(self) -> FloatArray:
        """Per actuator, the largest ``|tau_i|`` over the points (n_A,) [N m] or [N]."""
        return np.asarray(np.abs(self.torques).max(axis=0))

    @property
    def rms_torque(self) -> float:
        """The root mean square of the loads over the revolute actuators and the points [N m]."""
        return rms_of_kind(self.torques, self.kinds, False)

    @property
    def rms_force(self) -> float:
        """The root mean square of the loads over the prismatic actuators and the points [N]."""
        return rms_of_kind(self.torques, self.kinds, True)

    @property
    def peak_speed(self) -> float | None:
        """The largest ``|q_dot_i|`` over the revolute actuators and points [rad/s], if given."""
        return None if self.speeds is None else peak_of_kind(self.speeds, self.kinds, False)

    @property
    def peak_linear_speed(self) -> float | None:
        """The largest ``|q_dot_i|`` over the prismatic actuators and points [m/s], if given."""
        return None if self.speeds is None else peak_of_kind(self.speeds, self.kinds, True)

    @property
    def peak_power(self) -> float | None:
        """The largest ``sum |tau_i q_dot_i|`` over the actuators, over the points [W], if given."""
        if self.speeds is None:
            return None
        return float(np.abs(self.torques * self.speeds).sum(axis=1).max())

    @property
    def min_singularity_margin(self) -> float:
        """The smallest margin along the path."""
        return float(self.singularity_margin.min())

    @property
    def min_transmission(self) -> float:
        """The smallest transmission along the path."""
        return float(self.transmission.min())


def scheme_statics(
    mechanism: Mechanism,
    schemes: Sequence[InputScheme],
    configurations: ArrayLike,
    platform_centres_mm: ArrayLike,
    platform_rotations: ArrayLike,
    payload: Payload,
    *,
    joint_rates: ArrayLike | None = None,
    rtol: float = DEFAULT_RTOL,
) -> list[SchemeStatics]:
    """Loads, margins and transmission of every scheme at every configuration, batched.

    Parameters
    ----------
    mechanism
        The mechanism.
    schemes
        Schemes actuating ``mobility`` joints each.
    configurations
        Joint values along the path, shape (n, n_joints) [rad] or [mm].
    platform_centres_mm, platform_rotations
        The platform pose at each configuration, (n, 3) [mm] and (n, 3, 3).
    payload
        What the platform carries.
    joint_rates
        Every joint's rate at each configuration (n, n_joints) [rad/s] or
        [mm/s], for example forward differences of the path; gives each
        scheme's speeds and power.
    rtol
        A scheme whose margin is at most ``rtol`` is singular there: infinite
        loads, transmission 0.
    """
    qs = as_array(configurations, (-1, mechanism.n_joints), "configurations")
    n_points = qs.shape[0]
    centres = as_array(platform_centres_mm, (n_points, 3), "platform_centres_mm")
    rotations = as_array(platform_rotations, (n_points, 3, 3), "platform_rotations")
    if not schemes:
        return []
    actuated, passive = scheme_joint_sets(mechanism, schemes)
    g, margin, _ = platform_jacobians(mechanism, qs, centres, actuated, passive, rtol)
    singular = margin <= rtol
    prismatic = mechanism.prismatic[actuated]  # (m, |A|)
    torques = np.where(singular[..., None], np.inf,
                       holding_loads(g, prismatic, payload, centres, rotations))
    transmission, condition = _transmission(g, prismatic, singular,
                                            mechanism.characteristic_length_mm)
    rates = (None if joint_rates is None else
             as_array(joint_rates, (n_points, mechanism.n_joints), "joint_rates"))
    return [SchemeStatics(s, torques[:, i], margin[:, i], transmission[:, i], condition[:, i],
                          None if rates is None else actuator_rates(s, mechanism, rates),
                          prismatic[i])
            for i, s in enumerate(schemes)]


def platform_jacobians(mechanism: Mechanism, qs: FloatArray, centres: FloatArray,
                       actuated: np.ndarray, passive: np.ndarray,
                       rtol: float) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Each scheme's map from actuated rates to the platform twist, its margin, its passive rates.

    ``actuated`` and ``passive`` hold each scheme's joint positions (m, n_A)
    and (m, n_P) (:func:`~dualarm_opt.schemes.scheme.scheme_joint_sets`).
    Returns ``g`` (n, m, 6, n_A) in native units (twists about the platform
    centres), the singularity margin (n, m) and the passive joints' rates per
    actuated rate (n, m, n_P, n_A), native units, from the loop closure;
    where the margin is at most ``rtol`` the maps are meaningless (computed
    with the passive block replaced).
    """
    twists = shift_twists(mechanism.twists_many(qs), centres)  # (n, 6, N) about the centres
    k = mechanism.closure.matrix(twists)
    length = mechanism.characteristic_length_mm
    margin = conditioning(scale_twists(k, length, mechanism.prismatic), passive)  # (n, m)
    singular = margin <= rtol
    k_a = np.moveaxis(k[:, :, actuated], 2, 1)  # (n, m, rows, n_A)
    k_p = np.moveaxis(k[:, :, passive], 2, 1)  # (n, m, rows, rows)
    eye = np.eye(passive.shape[1])
    k_p = np.where(singular[..., None, None], eye, k_p)  # solvable; masked by the caller
    rates_p = -np.linalg.solve(k_p, k_a)  # (n, m, n_P, n_A): passive rates per actuated rate
    limb1 = np.zeros(mechanism.n_joints, dtype=bool)
    limb1[mechanism.limb_slices[0]] = True
    j1 = np.where(limb1, twists, 0.0)  # limb 1's twists, zero elsewhere
    g = (np.moveaxis(j1[:, :, actuated], 2, 1)
         + np.moveaxis(j1[:, :, passive], 2, 1) @ rates_p)  # (n, m, 6, n_A), native units
    return g, margin, np.asarray(rates_p, dtype=float)


def holding_loads(g: FloatArray, prismatic: np.ndarray, payload: Payload, centres: FloatArray,
           rotations: FloatArray) -> FloatArray:
    """The actuator loads (n, m, n_A) [N m, N] that hold the payload's wrench.

    ``g`` is each scheme's map from actuated rates to the platform twist
    (:func:`platform_jacobians`) and ``prismatic`` (m, n_A) which actuators
    are prismatic; ``centres`` and ``rotations`` are the platform poses.
    """
    g_si = twist_scaling(MM_PER_M, prismatic).scale(g)  # mm to m
    wrench = payload.wrenches(centres, rotations)  # (n, 6), moments about the world origin
    wrench[:, :3] -= np.cross(centres / MM_PER_M, wrench[:, 3:])  # about the centres
    return np.asarray(-np.einsum("nmra,nr->nma", g_si, wrench))


def _transmission(g: FloatArray, prismatic: np.ndarray, singular: np.ndarray,
                  length_mm: float) -> tuple[FloatArray, FloatArray]:
    """The scaled map's smallest singular value (0 where singular) and its condition number."""
    scaled = twist_scaling(length_mm, prismatic).scale(g)
    smallest, largest = singular_value_extremes(scaled)
    transmission = np.where(singular, 0.0, smallest)
    with np.errstate(divide="ignore"):
        condition = np.where(singular | (smallest == 0), np.inf, largest / smallest)
    return transmission, condition


#: Below this ratio of the Gram matrix's extreme eigenvalues (a singular-value
#: ratio of 1e-4) :func:`singular_value_extremes` takes the exact SVD.
GRAM_RTOL = 1e-8


def singular_value_extremes(matrices: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The smallest and largest singular value of each matrix of a stack (..., r, c).

    From the eigenvalues of the smaller Gram matrix (``M M^T`` or ``M^T M``),
    about twice as fast as a batched SVD; where their ratio is at most
    :data:`GRAM_RTOL` the squared condition would cost accuracy, so those
    matrices take the exact SVD. Elsewhere the relative error of the
    smallest value is below ``1e-16 / GRAM_RTOL = 1e-8``.
    """
    rows, cols = matrices.shape[-2:]
    swapped = np.swapaxes(matrices, -1, -2)
    gram = matrices @ swapped if rows <= cols else swapped @ matrices
    eigenvalues = np.linalg.eigvalsh(gram)
    smallest = np.sqrt(np.clip(eigenvalues[..., 0], 0.0, None))
    largest = np.sqrt(eigenvalues[..., -1])
    unsure = eigenvalues[..., 0] <= GRAM_RTOL * eigenvalues[..., -1]
    if np.any(unsure):
        exact = np.linalg.svd(matrices[unsure], compute_uv=False)
        smallest[unsure], largest[unsure] = exact[..., -1], exact[..., 0]
    return smallest, largest


def path_statics(
    mechanism: Mechanism,
    schemes: Sequence[InputScheme],
    q: ArrayLike,
    trajectory: Trajectory,
    payload: Payload,
    *,
    rtol: float = DEFAULT_RTOL,
) -> list[SchemeStatics]:
    """:func:`scheme_statics` along a solved trajectory, with speeds and power.

    The platform pose at each point is the one the first limb reaches (the
    pose ``G_A`` is taken through), and every joint's rate the central
    difference of ``q`` in time (:func:`~dualarm_opt.physics.motion.joint_motion`
    with ``"central"``: second order inside, one-sided at the two ends), so
    loads and rates are known at the same n points.

    ``q`` holds the solved joints, shape (n points of ``trajectory``,
    n_joints) [rad] or [mm].
    """
    q = as_array(q, (trajectory.n_points, mechanism.n_joints), "q")
    centres, rotations = mechanism.platform_poses(q)
    rates = joint_motion(q, trajectory, "central").velocity
    return scheme_statics(mechanism, schemes, q, centres[:, 0], rotations[:, 0], payload,
                          joint_rates=rates, rtol=rtol)


def actuator_rates(scheme: InputScheme, mechanism: Mechanism,
                   joint_rates: ArrayLike) -> FloatArray:
    """The scheme's actuated rates in SI units (rad/s, or m/s for a prismatic joint), (n, n_A).

    ``joint_rates`` holds every joint's rate (n, n_joints) [rad/s] or [mm/s].
    """
    actuated = list(scheme.positions)
    rates = as_array(joint_rates, (-1, mechanism.n_joints), "joint_rates")[:, actuated]
    prismatic = mechanism.prismatic[actuated]
    return np.asarray(np.where(prismatic, rates / MM_PER_M, rates))
