"""The criteria a design minimises, as CasADi expressions of the joint paths and parameters.

Each is the library's own criterion of the same name
(:data:`~dualarm_opt.selection.criteria.CRITERION_REGISTRY`), written
symbolically and computed the same way:

- ``q_paper``: Q of eq. (15), the sample variance of each actuated joint's
  acceleration (the difference method of :func:`~dualarm_opt.physics.motion.joint_motion`,
  which is linear in the path, so its matrix is taken from that function
  itself) summed over the scheme's actuated joints [rad^2/s^4];
- ``rms_torque``: the root mean square of the static actuator loads that hold
  the payload, over the actuators and points [N m];
- ``peak_torque``: the largest of their magnitudes [N m]; a max-type
  criterion, minimised through an epigraph variable ``t`` with ``-t <= tau <= t``
  at every actuator and point.

In the NLP, ``rms_torque`` is ``sqrt(s)`` with ``s >= mean(tau^2)`` and
``q_paper`` takes each actuated joint's mean acceleration as an
auxiliary variable (the variance is the least mean square about it), which
keeps the Hessian banded: the solve is about ten times faster than with the
variance's dense quadratic form.

With several trajectories the objective is the sum of the criterion over them.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import MappingProxyType

import casadi as ca
import numpy as np

from dualarm_opt.physics.motion import joint_motion
from dualarm_opt.trajectory import Trajectory


@dataclass(frozen=True)
class PathTerms:
    """What an objective is computed from, along one trajectory.

    Attributes
    ----------
    trajectory
        The planned trajectory.
    q
        The joint paths, symbolic (n_joints, n_points) [rad] or [mm].
    actuated
        The scheme's actuated joints, 0-based.
    loads
        The static actuator loads (n_A, n_points) [N m] or [N], symbolic.
    difference
        The difference method of Q.
    """

    trajectory: Trajectory
    q: ca.SX
    actuated: tuple[int, ...]
    loads: Callable[[], ca.SX]
    difference: str = "forward"


@dataclass(frozen=True)
class NLPTerms:
    """An objective's part of the NLP along one trajectory.

    Attributes
    ----------
    cost
        What the NLP minimises (its minimisers are the criterion's).
    constraints
        Expressions that must be >= 0 (an epigraph's), or an empty vector.
    """

    cost: ca.SX
    constraints: ca.SX


@dataclass(frozen=True)
class DesignObjective:
    """One objective of a design.

    Attributes
    ----------
    name
        The criterion's name (as in the selection).
    unit
        Its unit.
    value
        The criterion along one trajectory, exactly as the library computes it.
    n_auxiliary
        Auxiliary NLP variables it needs along one trajectory.
    formulation
        Its cost and constraints in the NLP, given the auxiliary variables.
    auxiliary_start
        The auxiliary variables' value at given paths (where the cost equals
        the criterion), to start the NLP from.
    needs_payload
        Whether it is computed from the payload's loads.
    quadratic
        Whether it is a quadratic of the joint paths alone, so that a solution
        is refined by second-order steps (:mod:`~dualarm_opt.design.refine`).
    """

    name: str
    unit: str
    value: Callable[[PathTerms], ca.SX]
    n_auxiliary: Callable[[PathTerms], int]
    formulation: Callable[[PathTerms, ca.SX], NLPTerms]
    auxiliary_start: Callable[[PathTerms], ca.SX]
    needs_payload: bool = False
    quadratic: bool = False


def acceleration_matrix(trajectory: Trajectory, difference: str) -> np.ndarray:
    """The (n_acc, n_points) matrix taking a joint's path to its accelerations [1/s^2].

    The difference methods are linear in the path, so each column is
    :func:`~dualarm_opt.physics.motion.joint_motion` of one unit path: the
    library's own computation, not a copy of it.
    """
    identity = np.eye(trajectory.n_points)
    return joint_motion(identity, trajectory, difference).acceleration


def _accelerations(terms: PathTerms) -> list[ca.SX]:
    """Each actuated joint's accelerations along the path (n_acc, 1) [rad/s^2]."""
    d2 = ca.DM(acceleration_matrix(terms.trajectory, terms.difference))
    return [d2 @ terms.q[j, :].T for j in terms.actuated]


def _q_paper(terms: PathTerms) -> ca.SX:
    """Q of eq. (15) along the path [rad^2/s^4]."""
    total = ca.SX(0)
    for a in _accelerations(terms):
        n = a.numel()
        total += ca.sumsqr(a - ca.sum1(a) / n) / (n - 1)
    return total


def _q_paper_nlp(terms: PathTerms, means: ca.SX) -> NLPTerms:
    """Q with each joint's mean acceleration as a variable.

    ``min_mu sum (a - mu)^2`` is the variance's numerator, and the NLP's
    Hessian stays banded instead of dense.
    """
    cost = ca.SX(0)
    for k, a in enumerate(_accelerations(terms)):
        cost += ca.sumsqr(a - means[k]) / (a.numel() - 1)
    return NLPTerms(cost, ca.SX(0, 1))


def _mean_accelerations(terms: PathTerms) -> ca.SX:
    return ca.vertcat(*[ca.sum1(a) / a.numel() for a in _accelerations(terms)])


def _rms_torque(terms: PathTerms) -> ca.SX:
    """The root mean square of the static actuator loads [N m]."""
    loads = terms.loads()
    return ca.sqrt(ca.sumsqr(loads) / loads.numel())


def _mean_square(terms: PathTerms) -> ca.SX:
    loads = terms.loads()
    return ca.sumsqr(loads) / loads.numel()


def _rms_nlp(terms: PathTerms, bound: ca.SX) -> NLPTerms:
    """The RMS through a variable ``s >= mean(tau^2)``, the cost ``sqrt(s)``.

    The constraint's Hessian is block-diagonal over the points, where
    ``sqrt(mean(tau^2))`` itself would couple every point with every other.
    """
    return NLPTerms(ca.sqrt(bound[0]), bound[0] - _mean_square(terms))


def _peak_torque(terms: PathTerms) -> ca.SX:
    """The largest static actuator load magnitude [N m]."""
    return ca.mmax(ca.fabs(terms.loads()))


def _peak_nlp(terms: PathTerms, bound: ca.SX) -> NLPTerms:
    """The peak through an epigraph variable ``t``: ``-t <= tau <= t`` everywhere."""
    loads = ca.vec(terms.loads())
    return NLPTerms(bound[0], ca.vertcat(bound[0] - loads, bound[0] + loads))


_OBJECTIVES = {o.name: o for o in (
    DesignObjective("q_paper", "rad^2/s^4", _q_paper, lambda t: len(t.actuated), _q_paper_nlp,
                    _mean_accelerations, quadratic=True),
    DesignObjective("rms_torque", "N m", _rms_torque, lambda t: 1, _rms_nlp, _mean_square,
                    needs_payload=True),
    DesignObjective("peak_torque", "N m", _peak_torque, lambda t: 1, _peak_nlp, _peak_torque,
                    needs_payload=True),
)}
#: The objectives a design can minimise, by name (read-only).
DESIGN_OBJECTIVES: Mapping[str, DesignObjective] = MappingProxyType(_OBJECTIVES)
