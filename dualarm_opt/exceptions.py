"""Exceptions raised by ``dualarm_opt``.

Every error the library raises on bad input or failed computation derives from
:class:`.DualArmOptError`, so callers can catch one class; the subclasses carry
the data that describes the problem.

A message names the library's own parameters, never a front end's options:
what to pass as the caller would write it (``force=True``, ``trajectory=...``),
or, for what is wrong with a value, the parameter's name first
(``duration_s: ...``). Such an error records the parameter
(:attr:`DualArmOptError.parameter`), and a front end names its own option for
it instead (the command line: ``--force``, ``--duration-s``).
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any


class DualArmOptError(Exception):
    """Root of every exception raised by ``dualarm_opt``.

    Parameters
    ----------
    *args
        The message (and any other argument of :class:`Exception`).
    parameter
        The parameter of the raising call that the message names, if it
        names one (see the module docstring).
    """

    def __init__(self, *args: object, parameter: str | None = None) -> None:
        super().__init__(*args)
        #: The parameter the message names (``"force"``, ``"duration_s"``), or None.
        self.parameter = parameter


class InvalidParameterError(DualArmOptError, ValueError):
    """A model or solver parameter is out of its admissible range."""


class InvalidInputError(DualArmOptError, ValueError):
    """An array has the wrong shape, holds NaN or infinity, or is otherwise malformed."""


class UnknownNameError(DualArmOptError, KeyError):
    """A name (solver, trajectory, configuration) is not registered.

    Parameters
    ----------
    kind
        What was looked up, for example ``"solver"``.
    name
        The name that was asked for.
    available
        The names that exist.
    """

    def __init__(self, kind: str, name: str, available: Iterable[str]) -> None:
        self.kind = kind
        self.name = name
        self.available = tuple(sorted(available))
        super().__init__(
            f"unknown {kind} {name!r}; available: {', '.join(self.available)}"
        )

    def __str__(self) -> str:
        """Return the message without the quotes :class:`KeyError` adds."""
        return str(self.args[0])

    def __reduce__(self) -> tuple[type[UnknownNameError], tuple[str, str, tuple[str, ...]]]:
        """Pickle with the constructor's arguments (for worker processes)."""
        return (type(self), (self.kind, self.name, self.available))


class PluginError(DualArmOptError):
    """A plugin cannot be used: its entry point fails to load or gives the wrong object.

    Also raised when two distributions offer one name in one entry-point group.
    The message names the entry points and their distributions.

    Parameters
    ----------
    message
        What went wrong, naming the entry points and distributions.
    group
        The entry-point group, for example ``"dualarm_opt.mechanisms"``.
    name
        The entry point's name (the mechanism, trajectory or solver name).
    distributions
        The distributions concerned, as ``"name version"``.
    """

    def __init__(self, message: str, group: str, name: str,
                 distributions: tuple[str, ...]) -> None:
        super().__init__(message)
        self.group = group
        self.name = name
        self.distributions = distributions

    def __reduce__(self) -> tuple[type[PluginError], tuple[str, str, str, tuple[str, ...]]]:
        """Pickle with the constructor's arguments (for worker processes)."""
        return (type(self), (str(self.args[0]), self.group, self.name, self.distributions))


class InputFileError(DualArmOptError, ValueError):
    """A configuration or trajectory file is missing or malformed."""


class OutputPathError(DualArmOptError, ValueError):
    """An output file or folder cannot be written (checked before any work starts)."""


class DesignInfeasibleError(DualArmOptError):
    """No start of a design reached a solution that closes the chain within its bounds.

    Attributes
    ----------
    starts
        Every start's outcome (:class:`~dualarm_opt.design.design.StartOutcome`).
    """

    def __init__(self, message: str, starts: tuple[Any, ...]) -> None:
        super().__init__(message)
        self.starts = starts


class IKFailedError(DualArmOptError):
    """Inverse kinematics failed at a point of a trajectory.

    Parameters
    ----------
    point_index
        0-based index of the first failing point, as in the trajectory file.
    limb
        1-based number of the failing limb.
    position_error_mm
        Residual position error of the returned solution [mm].
    orientation_error_rad
        Residual orientation error (geodesic angle) [rad].
    status
        The solver's status text.
    solver
        Registry name of the solver, when known.
    seed
        Seed of the trajectory solve, when known.
    limb_name
        Name of the failing limb, when known.
    """

    def __init__(
        self,
        point_index: int,
        limb: int,
        position_error_mm: float,
        orientation_error_rad: float,
        status: str,
        solver: str | None = None,
        seed: int | None = None,
        limb_name: str | None = None,
    ) -> None:
        self.point_index = point_index
        self.limb = limb
        self.limb_name = limb_name
        self.position_error_mm = position_error_mm
        self.orientation_error_rad = orientation_error_rad
        self.status = status
        self.solver = solver
        self.seed = seed
        run = "" if solver is None else f" ({solver}" + ("" if seed is None else f", seed {seed}")
        run += ")" if run else ""
        super().__init__(
            f"inverse kinematics failed{run} at point {point_index} (limb {limb}"
            f"{'' if limb_name is None else f' {limb_name!r}'}): "
            f"position error {position_error_mm:.3g} mm, orientation error "
            f"{orientation_error_rad:.3g} rad ({status})"
        )

    def __reduce__(
        self,
    ) -> tuple[type[IKFailedError],
               tuple[int, int, float, float, str, str | None, int | None, str | None]]:
        """Pickle with the constructor's arguments (for worker processes)."""
        return (type(self), (self.point_index, self.limb, self.position_error_mm,
                             self.orientation_error_rad, self.status, self.solver, self.seed,
                             self.limb_name))


class ForwardKinematicsError(DualArmOptError):
    """The motors' values set no configuration at a point of a path.

    Parameters
    ----------
    message
        What failed: an actuation singularity (with the margin) or loops that
        do not close (with the residual).
    point_index
        0-based index of the point.
    """

    def __init__(self, message: str, point_index: int) -> None:
        super().__init__(f"forward kinematics failed at point {point_index}: {message}")
        self.point_index = point_index


class MechanismFileError(InputFileError):
    """A mechanism file or one of its URDF files is malformed; the message names the key."""


class MasslessLimbWarning(UserWarning):
    """A limb's links carry no mass (no ``<inertial>`` in its URDF, say).

    Its dynamics then hold only the payload, the motors and the rotors; the
    warning names the limbs, so such forces are never taken for a robot's own.
    """
