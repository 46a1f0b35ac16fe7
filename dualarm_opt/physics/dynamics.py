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

The motions the closure allows are ``qdot = B z``, ``B`` (N x n_A) a basis
of the null space of the loop-closure matrix at each point, shared by every
scheme; then ``H = B_P B_A^-1`` and the forces are
``tau_A = B_A^-T B^T tau_tree`` (the same equation, with one n_A x n_A
solve per scheme and point: for the Stewart platform 6 x 6 in place of the
30 x 30 passive block). Schemes are solved in chunks of at most
:data:`CHUNK_ENTRIES` matrix entries, so the memory stays bounded whatever
their number.

**Actuation singularities.** Where the passive block ``K_P`` is singular
the scheme does not control the chain and its forces are unbounded; each
result carries its :class:`~dualarm_opt.physics.singularity.PathSingularity`
(:mod:`~dualarm_opt.physics.singularity`). A scheme with a singular point
or a crossing is not :attr:`~SchemeDynamics.bounded`: its sampled forces
are not its peak, and the dynamic criteria of a selection rank it last.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TypeVar

import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray, as_array
from dualarm_opt.checks import positive_float
from dualarm_opt.exceptions import InvalidInputError, InvalidParameterError, MasslessLimbWarning
from dualarm_opt.mechanism import Mechanism, check_mechanism
from dualarm_opt.mechanism.inertia import MAX_INERTIA_KG_M2, MAX_MASS_KG
from dualarm_opt.mechanism.limb import Limb
from dualarm_opt.physics.actuator_kinds import BoolArray, actuator_kinds, peak_of_kind
from dualarm_opt.physics.limb_dynamics import LimbDynamics
from dualarm_opt.physics.motion import point_rates
from dualarm_opt.physics.singularity import (
    PathSingularity,
    oriented_null_basis,
    path_singularities,
    path_singularity,
)
from dualarm_opt.physics.statics import Payload, holding_loads
from dualarm_opt.schemes import (
    DEFAULT_RTOL,
    InputScheme,
    as_schemes,
    scale_twists,
    scheme_joint_sets,
    shift_twists,
)
from dualarm_opt.units import MM_PER_M

#: Entries (points x schemes x n_A x n_A) of the actuated null-space blocks solved at once:
#: bounds the memory of :meth:`ChainDynamics.scheme_dynamics` (about 32 MB an array).
CHUNK_ENTRIES = 1 << 22

_T = TypeVar("_T")


@dataclass(frozen=True)
class Motors:
    """The motors a scheme puts on the mechanism.

    Attributes
    ----------
    mass_kg
        Point mass at the origin of every actuated joint, carried by the
        joint's parent link [kg], from 0 to
        :data:`~dualarm_opt.mechanism.inertia.MAX_MASS_KG` (1,000 t, the
        payload's bound).
    rotor_inertia_kg_m2
        Reflected rotor inertia about the axis of every revolute actuator
        [kg m^2]: its force gains ``J`` times the joint's acceleration; from 0
        to :data:`~dualarm_opt.mechanism.inertia.MAX_INERTIA_KG_M2` (1e12).
    """

    mass_kg: float = 0.0
    rotor_inertia_kg_m2: float = 0.0

    def __post_init__(self) -> None:
        """Both finite, >= 0 and within their bounds."""
        for name, bound, unit in (("mass_kg", MAX_MASS_KG, "kg"),
                                  ("rotor_inertia_kg_m2", MAX_INERTIA_KG_M2, "kg m^2")):
            value = positive_float(f"motor {name}", getattr(self, name), allow_zero=True)
            if value > bound:
                raise InvalidParameterError(f"motor {name} must be at most {bound:g} {unit}, "
                                            f"got {value:g}: a unit mistake?")
            object.__setattr__(self, name, value)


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
        Actuator forces (n, n_A) [N m], or [N] for a prismatic actuator;
        infinite at the points where the scheme is singular.
    speeds
        Actuator rates (n, n_A) [rad/s], or [m/s].
    singularity
        Where the scheme meets an actuation singularity along the path, or
        None when unknown (a result built by hand).
    prismatic
        Per actuator, whether it is prismatic (n_A,); None: every actuator
        is revolute.

    The figures (peak, RMS, power, energy) are those of the samples, a peak
    or an RMS over the actuators of one kind
    (:mod:`~dualarm_opt.physics.actuator_kinds`); they are infinite where a
    point is singular. A scheme that crosses a
    singularity between two points keeps finite samples, but its forces are
    unbounded in between: see :attr:`bounded`.
    """

    scheme: InputScheme
    times_s: FloatArray
    torques: FloatArray
    speeds: FloatArray
    singularity: PathSingularity | None = None
    prismatic: BoolArray | None = None

    @property
    def kinds(self) -> BoolArray:
        """Per actuator, whether it is prismatic (n_A,)."""
        return actuator_kinds(self.prismatic, self.torques.shape[1])

    @property
    def bounded(self) -> bool:
        """Whether the forces are bounded along the path (no singular point, no crossing)."""
        return self.singularity is None or self.singularity.bounded

    @property
    def power(self) -> FloatArray:
        """Mechanical power of each actuator (n, n_A) [W]; infinite where a force is."""
        finite = np.isfinite(self.torques)
        power: FloatArray = np.multiply(self.torques, self.speeds,
                                        out=np.full(self.torques.shape, np.inf), where=finite)
        return power

    @property
    def peak_torque(self) -> float:
        """The largest ``|tau|`` over the revolute actuators and the points [N m]."""
        return peak_of_kind(self.torques, self.kinds, False)

    @property
    def peak_force(self) -> float:
        """The largest ``|f|`` over the prismatic actuators and the points [N]."""
        return peak_of_kind(self.torques, self.kinds, True)

    @property
    def rms_torques(self) -> FloatArray:
        """Per actuator, the RMS of its force over the path's time (n_A,) [N m] or [N]."""
        return np.sqrt(_time_mean(self.torques**2, self.times_s))

    @property
    def rms_torque(self) -> float:
        """The largest RMS torque over the revolute actuators [N m]."""
        return peak_of_kind(self.rms_torques, self.kinds, False)

    @property
    def rms_force(self) -> float:
        """The largest RMS force over the prismatic actuators [N]."""
        return peak_of_kind(self.rms_torques, self.kinds, True)

    @property
    def peak_power(self) -> float:
        """The largest summed ``|tau_i qdot_i|`` over the points [W]."""
        return float(np.abs(self.power).sum(axis=1).max())

    @property
    def energy_j(self) -> float:
        """The positive mechanical work of all actuators over the path [J] (trapezoid rule)."""
        positive = np.clip(self.power, 0.0, None).sum(axis=1)
        return float(np.sum(0.5 * (positive[1:] + positive[:-1]) * np.diff(self.times_s)))


def check_regular(result: SchemeDynamics) -> SchemeDynamics:
    """``result`` if its scheme is singular at no point of the path, else an error naming it.

    Raises :class:`~dualarm_opt.exceptions.InvalidInputError` (its forces are
    infinite there): the one line the command line prints for such a
    ``--scheme``.
    """
    found = result.singularity
    if found is None or not found.singular_points:
        return result
    points = found.singular_points
    n = result.times_s.shape[0]
    where = ("at every point" if len(points) == n else
             f"at {len(points)} of the {n} path points (the first: point {points[0]})")
    raise InvalidInputError(
        f"scheme {' '.join(map(str, result.scheme.joints))} ({result.scheme.label}) is singular "
        f"{where}: its singularity margin is at most the rank tolerance there, so it does not "
        "control the chain and its forces are unbounded; choose another scheme (the candidates "
        "are those of 'dualarm-opt schemes')")


def _time_mean(values: FloatArray, times_s: FloatArray) -> FloatArray:
    """The mean over time of each column (trapezoid rule)."""
    dt = np.diff(times_s)
    integral = (0.5 * (values[1:] + values[:-1]) * dt[:, None]).sum(axis=0)
    return np.asarray(integral / (times_s[-1] - times_s[0]))


def path_rates(q: ArrayLike, times_s: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """Joint rates and accelerations at the path points, second order at any spacing.

    The rule of :func:`~dualarm_opt.physics.motion.point_rates`: three-point
    differences inside, with the cubic term that keeps the inner
    accelerations second order on uneven steps (it vanishes on equal ones),
    and one-sided differences at the two ends. ``q`` is (n, N) [rad] or
    [mm]; returns ``qdot`` and ``qddot`` (n, N) per second and per second
    squared. Needs at least 4 points.
    """
    times = as_array(times_s, (-1,), "times_s")
    n = times.shape[0]
    values = as_array(q, (n, -1), "q")
    if n < 4:
        raise InvalidInputError(f"dynamics needs at least 4 path points, got {n}")
    if np.any(np.diff(times) <= 0):
        raise InvalidInputError("the path's times must increase strictly")
    return point_rates(values, times)


def _payload_on_tip(payload: Payload, limb: Limb) -> FloatArray:
    """The payload as the first limb's tip-link body: mass, centre [mm], inertia (13,)."""
    grasp = np.asarray(limb.grasp)  # tip pose in the platform frame
    rotation = grasp[:3, :3]
    com_tip = rotation.T @ (np.asarray(payload.com_mm) - grasp[:3, 3])
    inertia = np.asarray(payload.inertia_kg_m2)
    return np.concatenate([[payload.mass_kg], com_tip, (rotation.T @ inertia @ rotation).ravel()])


@dataclass(frozen=True)
class _SharedPath:
    """What every scheme shares along one path (n points, N joints, n_A actuators).

    Attributes: the times [s]; every joint's rate and acceleration in SI
    units (n, N); the rate basis ``B`` (n, N, n_A, SI rates); ``B^T`` times
    the tree's forces (n, n_A) and per kg of motor at each joint
    (n, n_A, N); which joints are revolute (N,).
    """

    times_s: FloatArray
    rates_si: FloatArray
    accelerations_si: FloatArray
    basis: FloatArray
    base: FloatArray
    per_motor: FloatArray
    revolute: np.ndarray


def _chunk_dynamics(path: _SharedPath, schemes: Sequence[InputScheme], actuated: np.ndarray,
                    found: Sequence[tuple[float, int, FloatArray | None]], motors: Motors,
                    rtol: float) -> list[SchemeDynamics]:
    """The dynamics of a chunk of m schemes (``actuated`` (m, n_A), their margins ``found``)."""
    n = path.times_s.shape[0]
    singular = np.stack([np.zeros(n, dtype=bool) if f[2] is None else f[2] <= rtol
                         for f in found], axis=1)  # (n, m)
    tau, signs = _actuator_forces(path.basis, path.base, path.per_motor, actuated, singular,
                                  motors.mass_kg)
    rotor = np.where(path.revolute[actuated], motors.rotor_inertia_kg_m2, 0.0)  # (m, n_A)
    tau = tau + rotor[None] * path.accelerations_si[:, actuated]
    tau[singular] = np.inf
    speeds = path.rates_si[:, actuated]
    signs = np.where(singular, 0.0, signs)
    crossing = signs[:-1] * signs[1:] < 0  # (n - 1, m): det B_A changes sign
    prismatic = ~path.revolute[actuated]  # (m, n_A)
    return [SchemeDynamics(scheme, path.times_s, tau[:, j], speeds[:, j],
                           path_singularity(found[j], crossing[:, j], rtol), prismatic[j])
            for j, scheme in enumerate(schemes)]


class ChainDynamics:
    """Inverse dynamics of every limb of a mechanism, built once, for many schemes and paths."""

    def __init__(self, mechanism: Mechanism) -> None:
        self.mechanism = check_mechanism(mechanism)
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

    def scheme_dynamics(self, schemes: Sequence[InputScheme] | Sequence[Sequence[int]],
                        q: ArrayLike, times_s: ArrayLike, payload: Payload | None = None,
                        motors: Motors | None = None, *,
                        rtol: float = DEFAULT_RTOL) -> list[SchemeDynamics]:
        """Each scheme's actuator forces and rates along the path ``q`` (n, N) at ``times_s``.

        ``schemes`` are :class:`~dualarm_opt.schemes.scheme.InputScheme` or
        sequences of 1-based joint numbers
        (:func:`~dualarm_opt.schemes.scheme.as_schemes`). Each result carries
        its :class:`~dualarm_opt.physics.singularity.PathSingularity`; its
        forces are infinite where the scheme is singular (its margin at most
        ``rtol``).
        """
        mechanism = self.mechanism
        chosen = as_schemes(mechanism, schemes)
        payload, motors = _checked(payload, Payload, "payload"), _checked(motors, Motors, "motors")
        qs = as_array(q, (-1, mechanism.n_joints), "q")
        times = as_array(times_s, (qs.shape[0],), "times_s")
        qd, qdd = path_rates(qs, times)
        if not chosen:
            return []
        actuated, passive = scheme_joint_sets(mechanism, chosen)
        centres, rotations = mechanism.platform_poses(qs)
        twists = shift_twists(mechanism.twists_many(qs), centres[:, 0])  # about the centres
        scaled = scale_twists(mechanism.closure.matrix(twists),
                              mechanism.characteristic_length_mm, mechanism.prismatic)
        basis = oriented_null_basis(scaled) * self._si_per_scaled[None, :, None]
        base, per_motor = self._projected_forces(basis, qs, qd, qdd, payload, twists, centres,
                                                 rotations)
        si = 1.0 / self.scale
        path = _SharedPath(times, qd * si, qdd * si, basis, base, per_motor,
                           ~mechanism.prismatic)
        found = path_singularities(mechanism, chosen, qs, scaled, passive, rtol)
        step = max(1, CHUNK_ENTRIES // (qs.shape[0] * actuated.shape[1] ** 2))
        out: list[SchemeDynamics] = []
        for start in range(0, len(chosen), step):
            rows = slice(start, start + step)
            out += _chunk_dynamics(path, chosen[rows], actuated[rows], found[rows], motors, rtol)
        return out

    @property
    def _si_per_scaled(self) -> FloatArray:
        """Each joint's SI unit per unit of its scaled variable (L [m] for a prismatic one)."""
        length_m = self.mechanism.characteristic_length_mm / MM_PER_M
        return np.where(self.mechanism.prismatic, length_m, 1.0)

    def _projected_forces(self, basis: FloatArray, qs: FloatArray, qd: FloatArray,
                          qdd: FloatArray, payload: Payload, twists: FloatArray,
                          centres: FloatArray, rotations: FloatArray
                          ) -> tuple[FloatArray, FloatArray]:
        """``B^T`` times the tree's forces (n, n_A), and per kg of motor at each joint (n, n_A, N).

        The tree's forces include the extra wrench of the payload, held
        through the first limb (:func:`~dualarm_opt.physics.statics.holding_loads`
        of its twists about the platform centres).
        """
        tree, per_motor = self.tree_forces(qs, qd, qdd, payload)
        first = np.zeros(self.mechanism.n_joints, dtype=bool)
        first[self.mechanism.limb_slices[0]] = True
        j1 = np.where(first, twists, 0.0)[:, None]  # limb 1's twists as one "scheme"
        extra = holding_loads(j1, self.mechanism.prismatic[None], Payload(wrench=payload.wrench),
                              centres[:, 0], rotations[:, 0])[:, 0]
        base = np.einsum("nja,nj->na", basis, tree + extra)
        return base, np.einsum("nja,njk->nak", basis, per_motor)


def _checked(value: _T | None, kind: type[_T], name: str) -> _T:
    """``value``, or a default ``kind()`` for None, or an error naming ``name`` and the type."""
    if value is None:
        return kind()
    if not isinstance(value, kind):
        raise InvalidParameterError(f"{name} must be a {kind.__name__} or None, got "
                                    f"{type(value).__name__}")
    return value


def _actuator_forces(basis: FloatArray, base: FloatArray, per_motor: FloatArray,
                     actuated: np.ndarray, singular: np.ndarray,
                     motor_kg: float) -> tuple[FloatArray, FloatArray]:
    """The forces ``B_A^-T B^T tau`` (n, m, n_A) of m schemes, and the signs of ``det B_A`` (n, m).

    ``actuated`` (m, n_A) holds the schemes' 0-based joints and ``singular``
    (n, m) where they are singular: there the block is replaced by the
    identity (its forces are then meaningless, and set by the caller).
    """
    blocks = basis[:, actuated, :]  # (n, m, n_A rows, n_A)
    blocks = np.where(singular[..., None, None], np.eye(actuated.shape[1]), blocks)
    load = np.broadcast_to(base[:, None, :], blocks.shape[:3])
    if motor_kg:
        load = load + motor_kg * np.moveaxis(per_motor[:, :, actuated].sum(axis=3), 1, 2)
    tau = np.linalg.solve(np.swapaxes(blocks, 2, 3), load[..., None])[..., 0]
    return np.asarray(tau, dtype=float), np.asarray(np.sign(np.linalg.det(blocks)), dtype=float)
