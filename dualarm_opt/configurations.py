"""Configurations and trajectories a user names: a mechanism's own, or read from a file.

Each is checked before any work: a named pose exists, a configuration file
holds every joint, and where the analysis needs one, the configuration lies
within the joint limits and closes the chain. Where none is named, the study
defaults say which (:class:`~dualarm_opt.mechanism.study_defaults.StudyDefaults`).
"""

from __future__ import annotations

import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.exceptions import (
    DualArmOptError,
    InvalidInputError,
    InvalidParameterError,
    UnknownNameError,
)
from dualarm_opt.mechanism import Mechanism, StudyDefaults
from dualarm_opt.solvers import make_limb_solvers, solve_trajectory
from dualarm_opt.timing import retimed
from dualarm_opt.trajectory import MIN_POINTS, Trajectory, get_trajectory

#: What a configuration that does not close the chain is told to do.
CLOSE_HINT = ("give a configuration that closes it; `dualarm-opt home` finds one for a "
              "mechanism file with a [platform] table")


def named_configuration(mechanism: Mechanism, spec: str) -> FloatArray:
    """A named configuration of the mechanism or a JSON file's."""
    if spec in mechanism.configurations:
        return mechanism.configuration(spec)
    if spec.endswith(".json"):
        return mechanism.load_configuration(spec)
    raise UnknownNameError("configuration", spec, [*mechanism.configurations, "FILE.json"])


def closing(mechanism: Mechanism, q: FloatArray, what: str) -> FloatArray:
    """``q`` if it lies within the limits and closes the chain, else an error saying where not.

    ``what`` names the configuration in the message.
    """
    outside = np.flatnonzero((q < mechanism.lower_limits - 1e-9)
                             | (q > mechanism.upper_limits + 1e-9))
    if outside.size:
        k = int(outside[0])
        limb, joint = [(limb.name, joint.name) for limb in mechanism.limbs
                       for joint in limb.independent_joints][k]
        raise InvalidInputError(f"{what}: joint {joint} of limb {limb} is {q[k]:.6g}, outside "
                                f"its limits [{mechanism.lower_limits[k]:.6g}, "
                                f"{mechanism.upper_limits[k]:.6g}] (rad, or mm if prismatic)")
    try:
        mechanism.closure.closed_pose(q)
    except DualArmOptError as exc:
        raise InvalidInputError(f"{what}: {exc}; {CLOSE_HINT}") from None
    return q


def schemes_configuration(mechanism: Mechanism, spec: str | None,
                          defaults: StudyDefaults) -> FloatArray:
    """The configuration whose schemes are enumerated: it must close the chain.

    ``spec`` names it (default: the reference configuration of ``defaults``).
    A mechanism's own named poses besides ``home`` (such as a published
    robot's drawing pose) are analysed as defined; ``home`` and
    configuration files must close.
    """
    name = spec or defaults.reference_configuration
    q = named_configuration(mechanism, name)
    if name in mechanism.configurations and name != "home":
        return q
    return closing(mechanism, q, f"configuration {name}")


def mechanism_trajectory(mechanism: Mechanism, trajectory: str | None, defaults: StudyDefaults,
                         min_points: int = MIN_POINTS,
                         duration_s: float | None = None) -> Trajectory:
    """The trajectory ``trajectory`` (a name or a file), or else the one of ``defaults``.

    With ``duration_s`` [s] it is retimed over that duration by the quintic
    time law (:func:`~dualarm_opt.timing.retimed`), replacing any times it had.

    Raises
    ------
    ~dualarm_opt.exceptions.DualArmOptError
        One line: from the file or name (:func:`~dualarm_opt.trajectory.get_trajectory`),
        or, naming ``duration_s``, from a duration out of its range, too short
        for the time resolution, or a path the time law cannot time.
    """
    spec = trajectory or defaults.trajectory
    if spec is None:
        raise InvalidInputError(f"mechanism {mechanism.name!r} has no default trajectory; give "
                                "trajectory=...", parameter="trajectory")
    path = get_trajectory(spec, min_points=min_points)
    if duration_s is None:
        return path
    try:
        return retimed(path, duration_s)
    except InvalidParameterError as exc:
        raise InvalidParameterError(f"duration_s: {exc}", parameter="duration_s") from None
    except InvalidInputError as exc:
        raise InvalidInputError(f"duration_s: {exc}", parameter="duration_s") from None


def statics_configuration(mechanism: Mechanism, spec: str | None,
                          defaults: StudyDefaults) -> tuple[FloatArray, str]:
    """The configuration for a static analysis and its description: a closed one.

    The one named; without a name, ``home`` if it closes the loop, else the
    exact solution (the exact solver) at the first point of the default
    trajectory of ``defaults`` (a mechanism's own named poses need not close it).
    """
    if spec is not None:
        return closing(mechanism, named_configuration(mechanism, spec),
                       f"configuration {spec}"), spec
    home = mechanism.configuration("home")
    if defaults.trajectory is None:
        return closing(mechanism, home, "the home configuration"), "home"
    try:
        mechanism.closure.closed_pose(home)
        return home, "home"
    except DualArmOptError:
        trajectory = mechanism_trajectory(mechanism, None, defaults)
        ik = solve_trajectory(make_limb_solvers("exact", mechanism), trajectory)
        return ik.q[0], f"start of trajectory {trajectory.name} (solved by exact)"
