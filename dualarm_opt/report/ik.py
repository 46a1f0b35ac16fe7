"""Figures of a trajectory solve as JSON, text and CSV rows (``dualarm-opt ik``)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.mechanism import Mechanism
from dualarm_opt.solvers import TrajectoryIKResult


def _stats(values: FloatArray) -> dict[str, float]:
    return {"max": float(values.max()), "median": float(np.median(values))}


def ik_summary(result: TrajectoryIKResult) -> dict[str, Any]:
    """Accuracy, closure and timing figures of a trajectory solve."""
    times = result.solve_time_s.sum(axis=1)
    return {
        "solver": result.solver,
        "trajectory": result.trajectory.name,
        "points": result.trajectory.n_points,
        "all_success": result.all_success,
        "arm_points": int(result.success.size),
        "pose_reached": int(result.success.sum()),
        "position_reached": int(result.position_reached.sum()),
        "orientation_enforced": result.pins_orientation,
        "arm_points_by_method": result.method_counts(),
        "position_error_mm": _stats(result.position_error_mm),
        "orientation_error_rad": _stats(result.orientation_error_rad),
        "closure_gap_mm": _stats(result.closure_gap_mm),
        "closure_angle_rad": _stats(result.closure_angle_rad),
        "platform_error_mm": _stats(result.platform_error_mm),
        "platform_angle_rad": _stats(result.platform_angle_rad),
        "time_s": {"total": float(times.sum()), "per_point_median": float(np.median(times))},
    }


def ik_text(summary: Mapping[str, Any]) -> list[str]:
    """The summary of :func:`ik_summary` as lines of text; "reached" only when it is."""
    n, reached, total = summary["points"], summary["pose_reached"], summary["arm_points"]
    head = f"{summary['solver']} on {summary['trajectory']}: {n} points, "
    if summary["all_success"]:
        limbs = summary["arm_points"] // n
        head += f"{'both' if limbs == 2 else f'all {limbs}'} limbs reach the pose at every point"
    else:
        head += (f"pose reached at {reached} of {total} arm-points (position within tolerance "
                 f"at {summary['position_reached']})")
        if not summary["orientation_enforced"]:
            head += "; the objective does not enforce the orientation"
    rows = [("position error", "position_error_mm", "mm"),
            ("orientation error", "orientation_error_rad", "rad"),
            ("closure gap", "closure_gap_mm", "mm"),
            ("closure angle", "closure_angle_rad", "rad"),
            ("platform vs plan", "platform_error_mm", "mm"),
            ("platform angle", "platform_angle_rad", "rad")]
    lines = [head, f"{'methods':<18}" + ", ".join(
        f"{count} arm-points by {method}" for method, count in
        summary["arm_points_by_method"].items())]
    for label, key, unit in rows:
        lines.append(f"{label:<18}max {summary[key]['max']:.3e} {unit:<4} "
                     f"median {summary[key]['median']:.3e} {unit}")
    t = summary["time_s"]
    lines.append(f"{'solve time':<18}total {t['total']:.3f} s    per point median "
                 f"{t['per_point_median'] * 1e3:.3f} ms")
    return lines


def joint_columns(mechanism: Mechanism) -> list[str]:
    """Every independent joint's column: ``LIMB.JOINT_rad``, or ``LIMB.JOINT_mm`` if prismatic."""
    return [f"{limb.name}.{joint.name}_{joint.unit}"
            for limb in mechanism.limbs for joint in limb.independent_joints]


def ik_rows(mechanism: Mechanism, result: TrajectoryIKResult,
            errors: bool) -> list[dict[str, Any]]:
    """``ik --out`` rows: per point every joint by limb and joint name, and optionally errors.

    Columns ``point``, ``t_s`` (the arrival time [s], only for a trajectory
    with explicit times: a file's ``t_s``, or ``--duration-s``),
    ``LIMB.JOINT_rad`` (``_mm`` for a prismatic joint), and with ``errors``
    those of :meth:`~dualarm_opt.solvers.trajectory_result.TrajectoryIKResult.error_rows` by limb
    name.
    """
    columns = joint_columns(mechanism)
    times = result.trajectory.explicit_times_s
    rows = [{"point": i, **({} if times is None else {"t_s": float(times[i])}),
             **dict(zip(columns, q.tolist(), strict=True))}
            for i, q in enumerate(result.q)]
    if not errors:
        return rows
    names = [limb.name for limb in mechanism.limbs]
    return [{**row, **extra} for row, extra in zip(rows, result.error_rows(names), strict=True)]

