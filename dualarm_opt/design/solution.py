"""One solve of the design NLP, and its independent check on the numeric mechanism."""

from __future__ import annotations

from dataclasses import dataclass

from dualarm_opt.arrays import FloatArray

#: Largest gap [mm] and angle [rad] between a limb's tip and its planned pose in a
#: design that counts as closing the chain.
DESIGN_CLOSURE_MM = 1e-8
#: The same in angle [rad].
DESIGN_CLOSURE_RAD = 1e-10
#: Slack [rad] or [mm] of the joint limits and [1] of the margin bound in the check of a result.
BOUND_TOL = 1e-9


@dataclass(frozen=True)
class Solution:
    """One solve of the design NLP.

    Attributes
    ----------
    parameters
        The design parameters p, in the setup's order.
    paths
        Per trajectory, the joint paths (n_points, n_joints) [rad] or [mm].
    objective
        The criterion at the solution (summed over trajectories), unscaled.
    status
        IPOPT's return status.
    iterations
        IPOPT iterations.
    time_s
        Wall-clock time of the solve [s].
    """

    parameters: FloatArray
    paths: tuple[FloatArray, ...]
    objective: float
    status: str
    iterations: int
    time_s: float


@dataclass(frozen=True)
class Check:
    """An independent check of a solution on the numeric mechanism at its parameters.

    Attributes
    ----------
    closure_mm, closure_rad
        Largest gap and angle between a limb's tip and its planned pose.
    limit_violation
        Largest excess over the (shrunk) joint limits [rad] or [mm] (0 inside).
    min_margin
        The smallest singularity margin along the paths, as the library reports it.
    feasible
        Whether the chain closes within :data:`DESIGN_CLOSURE_MM` and
        :data:`DESIGN_CLOSURE_RAD`, the limits hold and the margin bound holds.
    """

    closure_mm: float
    closure_rad: float
    limit_violation: float
    min_margin: float
    feasible: bool
