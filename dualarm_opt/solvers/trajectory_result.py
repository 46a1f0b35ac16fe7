"""What a trajectory solve gives: every limb's joints, errors and methods, and the closure."""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.trajectory import Trajectory


@dataclass(frozen=True, kw_only=True)
class LimbPaths:
    """Every limb followed along a trajectory (k limbs, n points).

    Attributes
    ----------
    q
        Every independent joint, limb after limb, shape (n, n_joints) [rad] or [mm].
    position_error_mm, orientation_error_rad
        Per point and limb, shape (n, k) [mm], [rad].
    success, iterations, solve_time_s
        Per point and limb, shape (n, k); times in [s].
    status
        Per point, each limb's status text.
    methods
        Per point, the method that produced each limb's joints
        (:attr:`~dualarm_opt.solvers.base.IKResult.method`).
    """

    q: FloatArray
    position_error_mm: FloatArray
    orientation_error_rad: FloatArray
    success: np.ndarray[Any, np.dtype[np.bool_]]
    iterations: np.ndarray[Any, np.dtype[np.int64]]
    solve_time_s: FloatArray
    status: tuple[tuple[str, ...], ...]
    methods: tuple[tuple[str, ...], ...]

    def method_counts(self) -> dict[str, int]:
        """How many points (of every limb) each method produced, most first."""
        counts = Counter(method for row in self.methods for method in row)
        return dict(sorted(counts.items(), key=lambda item: (-item[1], item[0])))

    def methods_text(self) -> str:
        """The methods that produced the points, as a phrase (``"182 by ipopt"``)."""
        return ", ".join(f"{count} by {method}" for method, count in self.method_counts().items())


@dataclass(frozen=True, kw_only=True)
class TrajectoryIKResult(LimbPaths):
    """IK of every limb at every point of a trajectory (k limbs, n points).

    Besides the limbs' paths (:class:`.LimbPaths`):

    Attributes
    ----------
    solver
        Registry name of the solver.
    trajectory
        The trajectory solved.
    platform_error_mm, platform_angle_rad
        Per point and limb, the distance [mm] and angle [rad] between the
        platform pose implied by that limb's FK and the planned one, shape (n, k).
    closure_gap_mm, closure_angle_rad
        Per point, the largest distance [mm] between the platform centre
        implied by limb 1 and that implied by another limb, and the largest
        angle [rad] between their platform orientations, shape (n,): the
        closed chain is closed when both vanish.
    position_tol_mm, orientation_tol_rad
        The solver's tolerances that decide ``success`` [mm], [rad].
    pins_orientation
        Whether the solver's objective constrains the orientation
        (:attr:`~dualarm_opt.solvers.base.IKSolver.pins_orientation`).
    """

    solver: str
    trajectory: Trajectory
    platform_error_mm: FloatArray
    platform_angle_rad: FloatArray
    closure_gap_mm: FloatArray
    closure_angle_rad: FloatArray
    position_tol_mm: float
    orientation_tol_rad: float
    pins_orientation: bool

    @property
    def all_success(self) -> bool:
        """Whether every limb reached its pose at every point."""
        return bool(np.all(self.success))

    @property
    def position_reached(self) -> np.ndarray[Any, np.dtype[np.bool_]]:
        """Per point and limb, whether the position error is within the tolerance."""
        return np.asarray(self.position_error_mm <= self.position_tol_mm)

    @property
    def first_failure(self) -> tuple[int, int] | None:
        """(0-based point index, 1-based limb) of the first failure, or None."""
        bad = np.argwhere(~self.success)
        return None if bad.size == 0 else (int(bad[0, 0]), int(bad[0, 1]) + 1)

    def error_rows(self, limb_names: Sequence[str]) -> list[dict[str, Any]]:
        """Per point: each limb's pose errors and whether its pose is reached, the closure.

        Columns ``point``, per limb ``NAME`` of ``limb_names``
        ``position_error_NAME_mm``, ``orientation_error_NAME_rad``,
        ``platform_error_NAME_mm``, ``pose_reached_NAME``, then
        ``closure_gap_mm`` and ``closure_angle_rad``.
        """
        rows = []
        for i in range(self.trajectory.n_points):
            row: dict[str, Any] = {"point": i}
            for a, name in enumerate(limb_names):
                row[f"position_error_{name}_mm"] = float(self.position_error_mm[i, a])
                row[f"orientation_error_{name}_rad"] = float(self.orientation_error_rad[i, a])
                row[f"platform_error_{name}_mm"] = float(self.platform_error_mm[i, a])
                row[f"pose_reached_{name}"] = bool(self.success[i, a])
            row["closure_gap_mm"] = float(self.closure_gap_mm[i])
            row["closure_angle_rad"] = float(self.closure_angle_rad[i])
            rows.append(row)
        return rows
