"""What ``schemes`` and ``home`` print for a tree with loops: text and JSON.

Every number is finite in the JSON: a decision gap's ratio is null where one
side is empty.
"""

from __future__ import annotations

from typing import Any

from dualarm_opt.home.assembly import Assembly
from dualarm_opt.mechanism.tree import TreeMechanism
from dualarm_opt.report.schemes import json_number
from dualarm_opt.schemes.enumeration import DecisionGap
from dualarm_opt.schemes.tree_schemes import RANK_SEARCH_LIMIT, SchemeCount, TreeSchemes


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
            "rank": designers.rank, "weight": designers.weight, "reason": designers.reason},
        "decision_gap": _gap_json(result.decision_gap),
    }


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
        verdict = (f"valid, rank {designers.rank} by score" if designers.valid and designers.rank
                   else f"valid, ranked beyond the best {RANK_SEARCH_LIMIT}" if designers.valid
                   else f"not valid: {designers.reason}")
        lines.append(f"designers' motors ({', '.join(_names(tree, designers.joints))}; score "
                     f"{designers.weight:g}): {verdict}")
    lines += ["", f"best schemes by score ({result.method}):"]
    for i, (b, w) in enumerate(zip(result.schemes, result.weights, strict=True), start=1):
        lines.append(f"{i:>3}. {', '.join(_names(tree, b))}  (score {w:g})")
    if not result.schemes:
        lines.append("  none: no set of joints is valid at this configuration")
    return lines
