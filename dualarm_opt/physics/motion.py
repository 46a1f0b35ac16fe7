"""Joint velocities, accelerations and the motion index Q (paper eq. 14-15).

Forward differences follow eq. (14) exactly: with ``t_i = |P_{i+1} - P_i| / v``::

    omega_i = (theta_{i+1} - theta_i) / t_i          (n - 1 values)
    a_i     = (omega_{i+1} - omega_i) / t_i          (n - 2 values)

A trajectory with explicit times
(:attr:`~dualarm_opt.trajectory.trajectory.Trajectory.explicit_times_s`, for example
retimed by a quintic law) has steps t_i = T_{i+1} - T_i that vary from
one to the next, and there ``omega_i``, the mean rate over segment i, belongs to
the segment's middle: the acceleration divides by the time between two
middles, ``a_i = (omega_{i+1} - omega_i) / ((t_i + t_{i+1}) / 2)``, exact for a
parabola at any steps and equal, bit for bit, to eq. (14) when the two steps are
equal. At the constant path speed eq. (14) is kept as published, unequal
segments included, so the paper's numbers do not change.

Central differences (``numpy.gradient`` on the arrival times, n values each)
are an option. The index of eq. (15) is the sample variance (n - 1 in the
denominator) of each joint's acceleration curve, summed over a scheme's
actuated joints; each sample counts once, whatever its time step.

**Orders.** With h the largest step (tests measure each under refinement of
random uneven steps, ``tests/test_trajectory_input.py``):

- forward: ``omega_i`` is second order as the rate at the segment's middle,
  at any steps; ``a_i`` is second order on equal steps and first order on
  uneven ones: as the acceleration at ``T_{i+1}`` it errs by about
  ``(t_{i+1} - t_i) q'''/3`` (a quarter of that at the middle of the two
  middles), so it is second order only where the steps vary smoothly (a
  retimed path, where ``t_{i+1} - t_i = O(h^2)``);
- central: the velocity is second order inside at any steps and first order
  at the two ends (one-sided over one step); the acceleration, the same
  difference of that velocity, is second order inside on equal steps, first
  order inside on uneven ones, and does not converge at the first two and
  the last two points (on equal steps it tends to 1/2 and 3/4 of the
  acceleration there);
- :func:`point_rates` (rates and accelerations at the points): second order
  at every point and any steps.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray, as_array
from dualarm_opt.exceptions import InvalidInputError, UnknownNameError
from dualarm_opt.schemes import InputScheme
from dualarm_opt.trajectory import Trajectory

#: Difference methods, each with the fewest trajectory points whose accelerations
#: still have a sample variance (two samples): n - 2 forward, n central.
DIFFERENCES = {"forward": 4, "central": 3}


def check_difference(method: str) -> str:
    """``method`` if it is one of :data:`DIFFERENCES`, else :class:`.UnknownNameError`."""
    if method not in DIFFERENCES:
        raise UnknownNameError("difference method", method, DIFFERENCES)
    return method


@dataclass(frozen=True)
class MotionProfile:
    """Joint velocity and acceleration curves along a trajectory.

    Attributes
    ----------
    method
        ``"forward"`` (eq. 14) or ``"central"``.
    position_times_s
        Arrival time at each trajectory point [s].
    position
        Joint values, shape (n, n_joints) [rad, or mm for a prismatic joint].
    velocity_times_s, acceleration_times_s
        Time stamp of each sample [s] (segment starts for forward differences).
    velocity
        Joint velocities, shape (m, n_joints) [rad/s, or mm/s].
    acceleration
        Joint accelerations, shape (k, n_joints) [rad/s^2, or mm/s^2].
    """

    method: str
    position_times_s: FloatArray
    position: FloatArray
    velocity_times_s: FloatArray
    acceleration_times_s: FloatArray
    velocity: FloatArray
    acceleration: FloatArray

    @property
    def acceleration_variance(self) -> FloatArray:
        """Sample variance S^2 (n - 1) of each joint's acceleration [rad^2/s^4, or mm^2/s^4]."""
        return acceleration_variance(self.acceleration)


def joint_motion(
    q: ArrayLike, trajectory: Trajectory, method: str = "forward"
) -> MotionProfile:
    """Velocities and accelerations of joint curves along ``trajectory``.

    Parameters
    ----------
    q
        Joint values, shape (n, n_joints) [rad, or mm for a prismatic joint], one row
        per trajectory point.
    trajectory
        Gives the timing t_i: of eq. (14), or its explicit times.
    method
        ``"forward"`` (the paper's eq. 14; see the module for explicit times)
        or ``"central"``.
    """
    check_difference(method)
    q = as_array(q, (trajectory.n_points, -1), "joint values")
    if method == "forward":
        dt = trajectory.durations_s[:, None]
        velocity = np.diff(q, axis=0) / dt
        span = dt[:-1] if trajectory.explicit_times_s is None else (dt[:-1] + dt[1:]) / 2
        acceleration = np.diff(velocity, axis=0) / span
        starts = trajectory.times_s[:-1]
        return MotionProfile(method, trajectory.times_s, q, starts, starts[:-1], velocity,
                             acceleration)
    times = trajectory.times_s
    velocity = np.gradient(q, times, axis=0)
    acceleration = np.gradient(velocity, times, axis=0)
    return MotionProfile(method, times, q, times, times, velocity, acceleration)


def point_rates(q: ArrayLike, times_s: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """Joint rates and accelerations at the path points, second order at any steps.

    With ``h_i = T_{i+1} - T_i``, the slopes ``d_i = (q_{i+1} - q_i) / h_i`` and
    the divided differences ``D_i = q[T_{i-1}, T_i, T_{i+1}]`` and
    ``C_i = q[T_{i-1}, ..., T_{i+2}]`` (of the cubic through four points):

    - rates: inside the three-point ``(h_i d_{i-1} + h_{i-1} d_i) / (h_{i-1} + h_i)``,
      at the two ends the one-sided three-point formulas;
    - accelerations: inside ``2 D_i - (h_i - h_{i-1}) (C_{i-1} + C_i)``, the mean
      of the second derivatives at ``T_i`` of the two cubics through points
      ``i-2 .. i+1`` and ``i-1 .. i+2`` (only the one that exists next to an
      end); at the two ends the second derivative of the cubic through the
      four end points.

    Every formula is exact for cubics (the rates: for parabolas) and second
    order in the largest step however uneven the steps. On equal steps the
    cubic term vanishes (exactly, for steps equal to the last bit) and the
    accelerations inside are the three-point ``(q_{i+1} - 2 q_i + q_{i-1}) / h^2``;
    that rule alone is first order on uneven steps (it errs by about
    ``(h_i - h_{i-1}) q'''/3``).

    Parameters
    ----------
    q
        Joint values, shape (n, N) [rad] (or [mm] for a prismatic joint), n >= 4.
    times_s
        Arrival time at each point, shape (n,) [s], strictly increasing.

    Returns
    -------
    tuple of numpy.ndarray
        The rates (n, N) [rad/s, or mm/s] and the accelerations (n, N) [rad/s^2, or mm/s^2].

    Raises
    ------
    ~dualarm_opt.exceptions.InvalidInputError
        On fewer than 4 points, times that do not increase, NaN or a wrong shape.
    """
    times = as_array(times_s, (-1,), "times_s")
    n = times.shape[0]
    q = as_array(q, (n, -1), "joint values")
    if n < 4:
        raise InvalidInputError(f"rates at the points need at least 4 points, got {n}")
    h = np.diff(times)
    if np.any(h <= 0):
        raise InvalidInputError("the path's times must increase strictly")
    slope = np.diff(q, axis=0) / h[:, None]  # d_i, (n - 1, N)
    before, after = h[:-1, None], h[1:, None]  # h_{i-1} and h_i at the inner points
    second = (slope[1:] - slope[:-1]) / (before + after)  # D_i at points 1 .. n-2
    third = (second[1:] - second[:-1]) / (times[3:] - times[:-3])[:, None]  # C_i, 1 .. n-3
    rates, accelerations = np.empty_like(q), np.empty_like(q)
    rates[1:-1] = (after * slope[:-1] + before * slope[1:]) / (before + after)
    rates[0] = slope[0] - h[0] * second[0]
    rates[-1] = slope[-1] + h[-1] * second[-1]
    cubic = np.zeros_like(second)  # at each inner point: the mean of C_{i-1} and C_i
    cubic[1:] += third
    cubic[:-1] += third
    cubic[1:-1] /= 2
    accelerations[1:-1] = 2 * second - 2 * (after - before) * cubic
    accelerations[0] = 2 * second[0] - 2 * third[0] * (2 * h[0] + h[1])
    accelerations[-1] = 2 * second[-1] + 2 * third[-1] * (h[-2] + 2 * h[-1])
    return rates, accelerations


def acceleration_variance(acceleration: ArrayLike) -> FloatArray:
    """Sample variance (n - 1) of each column of ``acceleration`` [rad^2/s^4, or mm^2/s^4]."""
    a = as_array(acceleration, (-1, -1), "accelerations")
    if a.shape[0] < 2:
        raise InvalidInputError("the sample variance needs at least two acceleration samples")
    return np.asarray(np.var(a, axis=0, ddof=1))


def scheme_index(variances: ArrayLike, scheme: InputScheme) -> float:
    """Q of eq. (15): the variances [rad^2/s^4, mm^2/s^4] summed over the actuated joints."""
    v = as_array(variances, (-1,), "variances")
    if max(scheme.joints) > v.size:
        raise InvalidInputError(f"scheme {scheme} names joints beyond the {v.size} variances")
    return float(np.sum(v[list(scheme.positions)]))


def scheme_indices(variances: ArrayLike, schemes: Sequence[InputScheme]) -> list[float]:
    """Q of eq. (15) for every scheme, vectorised when they all actuate as many joints.

    Equal, bit for bit, to :func:`scheme_index` per scheme
    (numpy sums each row as it sums one scheme's variances).
    """
    sizes = {len(s.joints) for s in schemes}
    if len(sizes) != 1:
        return [scheme_index(variances, s) for s in schemes]
    v = as_array(variances, (-1,), "variances")
    index = np.array([s.positions for s in schemes])
    if index.max() >= v.size:
        bad = schemes[int(np.argmax(index.max(axis=1)))]
        raise InvalidInputError(f"scheme {bad} names joints beyond the {v.size} variances")
    return [float(x) for x in v[index].sum(axis=1)]
