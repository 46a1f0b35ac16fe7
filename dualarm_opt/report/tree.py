"""What ``schemes``, ``home``, ``ik`` and ``fk`` print for a tree with loops: text, JSON, CSV.

Every number is finite in the JSON: a decision gap's ratio is null where one
side is empty.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from dualarm_opt.home.assembly import Assembly
from dualarm_opt.mechanism.tree import TreeMechanism
from dualarm_opt.physics.closed_loop_fk import ForwardKinematics
from dualarm_opt.report.schemes import json_number
from dualarm_opt.rotations import rotvecs_from_matrices
from dualarm_opt.schemes.enumeration import DecisionGap
from dualarm_opt.schemes.tree_schemes import (
    RANK_SEARCH_LIMIT,
    DesignersVerdict,
    SchemeCount,
    TreeSchemes,
)
from dualarm_opt.selection.tree_selection import TreeCandidate
from dualarm_opt.solvers.closed_loop import OutputPath
from dualarm_opt.trajectory.output_paths import OutputPathTargets


def _names(tree: TreeMechanism, joints: tuple[int, ...] | list[int]) -> list[str]:
    return [tree.joint_names[j] for j in joints]


def _loops(tree: TreeMechanism) -> str:
    return f"{len(tree.loops)} loop" + ("" if len(tree.loops) == 1 else "s")


def _gap_json(gap: DecisionGap | None) -> dict[str, Any] | None:
    if gap is None:
        return None
    return {"largest_singular": gap.largest_singular, "smallest_regular": gap.smallest_regular,
            "ratio": json_number(gap.ratio), "sensitive": gap.sensitive}


def _gap_text(gap: DecisionGap | None) -> str:
    return "" if gap is None or gap.ratio == float("inf") else f" (decision gap {gap.ratio:.2g})"


def assembly_json(tree: TreeMechanism, assembly: Assembly) -> dict[str, Any]:
    """The assembly: its configuration, the gaps before and after, the steps."""
    return {
        "mechanism": tree.name, "joints": list(tree.joint_names),
        "units": list(tree.joint_units), "q": [float(v) + 0.0 for v in assembly.configuration],
        "loops": [{"frames": [loop.frame_a, loop.frame_b], "type": loop.kind,
                   "gap_mm": g, "angle_rad": a, "start_gap_mm": g0, "start_angle_rad": a0}
                  for loop, g, a, g0, a0 in zip(tree.loops, assembly.gaps.gap_mm,
                                                assembly.gaps.angle_rad,
                                                assembly.start_gaps.gap_mm,
                                                assembly.start_gaps.angle_rad, strict=True)],
        "iterations": assembly.iterations, "restarts": assembly.restarts, "seed": assembly.seed,
    }


def assembly_text(tree: TreeMechanism, assembly: Assembly) -> list[str]:
    """The lines ``home`` prints for a tree: the loops' gaps before and after, the joints."""
    lines = [f"{tree.name}: {tree.n_joints} joints, {_loops(tree)}, assembled from "
             f"the file's pose in {assembly.iterations} steps ({assembly.restarts} restarts, "
             f"seed {assembly.seed})", ""]
    header = f"{'loop':<40}  {'type':>4}  {'gap before':>12}  {'gap after':>22}"
    lines += [header, "-" * len(header)]
    for loop, g, a, g0 in zip(tree.loops, assembly.gaps.gap_mm, assembly.gaps.angle_rad,
                              assembly.start_gaps.gap_mm, strict=True):
        lines.append(f"{loop.name:<40}  {loop.kind:>4}  {g0:>9.4g} mm  {g:>9.2e} mm "
                     f"{a:>8.1e} rad")
    lines += ["", "q = " + ", ".join(f"{n} {v + 0.0:.6f} {u}" for n, v, u in zip(
        tree.joint_names, assembly.configuration, tree.joint_units, strict=True))]
    return lines


def _count_json(count: SchemeCount) -> dict[str, Any]:
    out: dict[str, Any] = {"candidates": count.candidates, "exact": count.exact}
    if count.estimate is not None:
        e = count.estimate
        out["estimate"] = {"value": e.estimate, "standard_error": e.standard_error,
                           "low": e.low, "high": e.high, "confidence": e.confidence,
                           "samples": e.samples, "valid_samples": e.valid, "seed": e.seed}
    return out


def _count_text(count: SchemeCount) -> str:
    if count.exact is not None:
        return f"{count.exact:,} valid schemes of {count.candidates:,} candidate sets (counted)"
    e = count.estimate
    assert e is not None
    return (f"about {e.estimate:,.0f} valid schemes of {count.candidates:,} candidate sets "
            f"({e.confidence:.0%} interval {e.low:,.0f} to {e.high:,.0f}, from {e.samples:,} "
            f"random sets)")


def tree_schemes_json(tree: TreeMechanism, assembly: Assembly,
                      result: TreeSchemes) -> dict[str, Any]:
    """``schemes --json`` on a tree: mobility, output mobility, idle, the best, the designers'."""
    analysis = result.analysis
    designers = result.designers
    return {
        "mechanism": tree.name, "model": "tree", "joints": list(tree.joint_names),
        "loops": [{"frames": [loop.frame_a, loop.frame_b], "type": loop.kind}
                  for loop in tree.loops],
        "assembly": {"gap_mm": assembly.gaps.worst_mm,
                     "angle_rad": assembly.gaps.worst_rad,
                     "iterations": assembly.iterations, "restarts": assembly.restarts},
        "configuration": [float(v) + 0.0 for v in assembly.configuration],
        "closure_rows": analysis.closure_rows, "closure_rank": analysis.closure_rank,
        "rank_gap": _gap_json(analysis.rank_gap), "mobility": analysis.mobility,
        "output_frame": analysis.output_frame, "output_frames": list(tree.output_frames),
        "output_mobility": analysis.output_mobility,
        "output_gap": _gap_json(analysis.output_gap), "idle": analysis.idle,
        "idle_moved": _names(tree, analysis.idle_moved), "mode": result.mode,
        "actuators": analysis.actuators(result.mode), "method": result.method,
        "per_group": None if result.per_group is None else list(result.per_group),
        "count": _count_json(result.count),
        "best": [{"joints": _names(tree, b), "numbers": [j + 1 for j in b], "weight": w}
                 for b, w in zip(result.schemes, result.weights, strict=True)],
        "designers": None if designers is None else {
            "motors": _names(tree, designers.joints), "valid": designers.valid,
            "rank": designers.rank, "better": designers.better, "weight": designers.weight,
            "reason": designers.reason, "note": designers.note},
        "decision_gap": _gap_json(result.decision_gap),
    }


def _verdict_text(designers: DesignersVerdict) -> str:
    """The designers' verdict in words: valid or why not, and where it ranks."""
    if not designers.valid:
        return f"not valid: {designers.reason}"
    if designers.note is not None:
        return f"valid, not ranked: {designers.note}"
    if designers.rank is None:
        return f"valid, ranked beyond the best {RANK_SEARCH_LIMIT}"
    return (f"valid; {designers.better} valid schemes score higher (rank {designers.rank}, "
            "ties in Table 2 order)")


def tree_schemes_text(tree: TreeMechanism, assembly: Assembly,
                      result: TreeSchemes) -> list[str]:
    """The lines ``schemes`` prints for a tree."""
    a = result.analysis
    lines = [f"{tree.name}: {tree.n_joints} joints, {_loops(tree)} "
             f"({a.closure_rows} closure rows), output frame {a.output_frame or 'none'}",
             f"assembled: loops closed to {assembly.gaps.worst_mm:.2e} mm, "
             f"{assembly.gaps.worst_rad:.2e} rad",
             f"closure rank {a.closure_rank}{_gap_text(a.rank_gap)}: mobility {a.mobility}"]
    if a.output_mobility is not None:
        lines.append(f"output mobility {a.output_mobility}{_gap_text(a.output_gap)}, idle "
                     f"motions {a.idle} (moving {len(a.idle_moved)} joints)")
    lines.append(f"mode {result.mode}: {a.actuators(result.mode)} actuators; "
                 + _count_text(result.count))
    designers = result.designers
    if designers is not None:
        lines.append(f"designers' motors ({', '.join(_names(tree, designers.joints))}; score "
                     f"{designers.weight:g}): {_verdict_text(designers)}")
    lines += ["", f"best schemes by score ({result.method}):"]
    for i, (b, w) in enumerate(zip(result.schemes, result.weights, strict=True), start=1):
        lines.append(f"{i:>3}. {', '.join(_names(tree, b))}  (score {w:g})")
    if not result.schemes:
        lines.append("  none: no set of joints is valid at this configuration")
    return lines


def output_path_rows(tree: TreeMechanism, path: OutputPathTargets,
                     solution: OutputPath) -> list[dict[str, Any]]:
    """``ik --out`` on a tree: per point its time [s], every joint [rad or mm] and errors."""
    times = path.trajectory.times_s
    return [{"point": i, "t_s": float(times[i]),
             **{n: float(v) + 0.0 for n, v in zip(tree.joint_names, q, strict=True)},
             "loop_gap_mm": float(solution.loop_gap_mm[i]),
             "output_error_mm": float(solution.output_error_mm[i])}
            for i, q in enumerate(solution.q)]


def output_path_json(tree: TreeMechanism, path: OutputPathTargets,
                     solution: OutputPath) -> dict[str, Any]:
    """``ik --json`` on a tree: the path, the method, the worst errors and the joints' travel."""
    steps = np.abs(np.diff(solution.q, axis=0)).max(axis=0) if len(solution.q) > 1 else (
        np.zeros(tree.n_joints))
    return {
        "mechanism": tree.name, "trajectory": path.trajectory.name,
        "points": int(solution.q.shape[0]), "duration_s": float(path.trajectory.times_s[-1]),
        "output_frames": list(tree.output_frames), "method": solution.method,
        "loop_gap_mm": float(solution.loop_gap_mm.max()),
        "loop_angle_rad": float(solution.loop_angle_rad.max()),
        "output_error_mm": float(solution.output_error_mm.max()),
        "output_angle_rad": float(solution.output_angle_rad.max()),
        "iterations": int(solution.iterations.sum()),
        "largest_step": {n: float(s) for n, s in zip(tree.joint_names, steps, strict=True)},
        "joint_units": list(tree.joint_units),
    }


def output_path_text(tree: TreeMechanism, path: OutputPathTargets, solution: OutputPath,
                     out: object | None) -> list[str]:
    """The lines ``ik`` prints for a tree."""
    data = output_path_json(tree, path, solution)
    lines = [f"{tree.name}: {data['points']} points of {data['trajectory']} for "
             f"{', '.join(tree.output_frames)} over {data['duration_s']:.3g} s, solved by "
             f"{solution.method} ({data['iterations']} steps)",
             f"loops closed to {data['loop_gap_mm']:.2e} mm, {data['loop_angle_rad']:.2e} rad; "
             f"output within {data['output_error_mm']:.2e} mm, "
             f"{data['output_angle_rad']:.2e} rad of its targets"]
    if out is not None:
        lines.append(f"every joint at every point written to {out}")
    return lines


def fk_rows(tree: TreeMechanism, result: ForwardKinematics) -> list[dict[str, Any]]:
    """``fk --out``: per point every joint [rad or mm], each output origin [mm], the margin."""
    rows = []
    for i, q in enumerate(result.q):
        row: dict[str, Any] = {"point": i}
        row.update({n: float(v) + 0.0 for n, v in zip(tree.joint_names, q, strict=True)})
        for frame, pose in zip(tree.output_frames, result.output_poses[i], strict=True):
            row.update({f"{frame}_{a}_mm": float(v) + 0.0 for a, v in zip("xyz", pose[:3, 3],
                                                                           strict=True)})
        row["margin"] = float(result.margins[i])
        rows.append(row)
    return rows


def fk_json(tree: TreeMechanism, actuated: tuple[int, ...],
            result: ForwardKinematics) -> dict[str, Any]:
    """``fk --json``: the motors, every point's configuration, output poses and margin."""
    return {
        "mechanism": tree.name, "motors": _names(tree, list(actuated)),
        "points": int(result.q.shape[0]), "joints": list(tree.joint_names),
        "q": [[float(v) + 0.0 for v in q] for q in result.q],
        "outputs": {frame: {"position_mm": result.output_poses[:, k, :3, 3].tolist(),
                            "rotation_vector_rad": rotvecs_from_matrices(
                                result.output_poses[:, k, :3, :3]).tolist()}
                    for k, frame in enumerate(tree.output_frames)},
        "margins": result.margins.tolist(),
        "closure_residual": float(result.closure_residual.max()),
    }


def fk_text(tree: TreeMechanism, actuated: tuple[int, ...], result: ForwardKinematics,
            out: object | None) -> list[str]:
    """The lines ``fk`` prints: per point the first output frame's origin and the margin."""
    lines = [f"{tree.name}: motors {', '.join(_names(tree, list(actuated)))}, "
             f"{result.q.shape[0]} points, loops closed to {result.closure_residual.max():.1e} "
             "(scaled residual)"]
    if tree.output_frames:
        lines.append(f"{'point':>5}  {tree.output_frames[0] + ' [mm]':>36}  {'margin':>8}")
        for i, pose in enumerate(result.output_poses[:, 0]):
            x, y, z = pose[:3, 3] + 0.0
            lines.append(f"{i:>5}  {x:>11.4f} {y:>11.4f} {z:>11.4f}  "
                         f"{result.margins[i]:>8.4f}")
    if out is not None:
        lines.append(f"every joint at every point written to {out}")
    return lines


def tree_selection_json(tree: TreeMechanism, mode: str,
                        ranking: tuple[TreeCandidate, ...]) -> dict[str, Any]:
    """``select --json`` on a tree: every candidate's figures, best first."""
    return {
        "mechanism": tree.name, "mode": mode, "output_frames": list(tree.output_frames),
        "candidates": [{"joints": _names(tree, list(c.joints)),
                        "numbers": [j + 1 for j in c.joints], "designers": c.designers,
                        "q_index": c.q_index, "peak_torque_nm": c.peak_torque_nm,
                        "peak_force_n": c.peak_force_n, "min_margin": c.min_margin,
                        "min_transmission": c.min_transmission,
                        "crossings": list(c.crossings), "bounded": c.bounded,
                        "idle_imbalance": c.imbalance,
                        "pareto": c.pareto}
                       for c in ranking],
    }


def _optional(value: float | None) -> str:
    return "-" if value is None else f"{value:.4f}"


def tree_selection_text(tree: TreeMechanism, mode: str,
                        ranking: tuple[TreeCandidate, ...]) -> list[str]:
    """The lines ``select`` prints for a tree: the candidates ranked by Q."""
    lines = [f"{tree.name}: {len(ranking)} candidates (mode {mode}) ranked by Q along the "
             "output path (the paper's criterion); * the designers' motors, P the Pareto set "
             "of Q, the peak loads and the margin; transmission: the least output speed per "
             "actuated speed (scaled)", "",
             f"{'#':>3}    {'Q':>11}  {'peak N m':>9}  {'peak N':>9}  {'margin':>7}  "
             f"{'transm.':>7}  motors"]
    for i, c in enumerate(ranking, start=1):
        mark = ("*" if c.designers else " ") + ("P" if c.pareto else " ")
        lines.append(f"{i:>3}{mark} {c.q_index:>11.4e}  {c.peak_torque_nm:>9.4g}  "
                     f"{c.peak_force_n:>9.4g}  {c.min_margin:>7.4f}  "
                     f"{_optional(c.min_transmission):>7}  "
                     f"{', '.join(_names(tree, list(c.joints)))}")
    return lines
