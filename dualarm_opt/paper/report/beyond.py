"""The paper study's section "Beyond the paper": the candidates' loads and margins under a payload.

The paper ranks the candidates by Q alone. This section sets beside Q, along
each trajectory and under the exact solver, the physical criteria of
:mod:`dualarm_opt.paper.physics` for its payload, and names the Pareto set
and the scheme the lexicographic rule recommends
(:mod:`dualarm_opt.selection.criteria`).
"""

from __future__ import annotations

import re
from collections.abc import Mapping

from dualarm_opt.paper.physics import PAPER_PAYLOAD, reference_criteria
from dualarm_opt.paper.published import PAPER_TABLE1
from dualarm_opt.selection import CriteriaResult, SelectionResult


def tie_rule(rtol: float) -> str:
    """When two values tie, in words: the rule of :func:`~dualarm_opt.selection.ranking.tie_groups`.

    For ``rtol = 1e-6``: ``"within 1e-6 of each other relative to the larger
    of the two (|a - b| <= 1e-6 max(|a|, |b|))"``.
    """
    r = re.sub(r"e([+-])0+(\d)", r"e\1\2", f"{rtol:g}")
    return (f"within {r} of each other relative to the larger of the two "
            f"(|a - b| <= {r} max(|a|, |b|))")


def beyond_section(selections: Mapping[str, SelectionResult]) -> list[str]:
    """The report's section "Beyond the paper", as lines."""
    payload = PAPER_PAYLOAD
    rtol = next(iter(selections.values())).tie_rtol
    lines = [
        "## Beyond the paper: actuator loads and singularity margin", "",
        f"The paper picks a scheme by Q alone. Here every candidate also carries a payload of "
        f"{payload.mass_kg:g} kg at the platform centre (its weight along -Z) along each "
        "trajectory, solved exactly. With frictionless passive joints the actuator loads are "
        "tau_A = -G_A^T w, G_A the actuation Jacobian from the actuated rates to the platform "
        "twist (docs: *Selection on physics*). **Peak torque** is the largest |tau_i| over the "
        "8 actuators and the path [N m]; **margin** the smallest, over the path, scaled "
        "singular value of the passive joints' closure matrix K_P over the largest of K "
        "(0: an actuation singularity); **transmission** the smallest singular value of the "
        "scaled G_A. The **Pareto set** holds the schemes no other beats on Q, peak torque and "
        "margin together; the **recommended** scheme is the lexicographic choice: the "
        f"lowest Q, and among the schemes whose Q ties with it (two values tie when "
        f"{tie_rule(rtol)}) the lowest "
        "peak torque, then the largest margin.", "",
    ]
    for traj, result in selections.items():
        criteria = reference_criteria(result)
        lines += [f"### Trajectory {traj} (solver {result.reference.solver})", "",
                  "| scheme | Q [rad²/s⁴] | peak torque [N m] | rms torque [N m] | margin "
                  "| transmission | Pareto |", "|---|---|---|---|---|---|---|"]
        for scheme, statics in zip(criteria.candidates, criteria.statics, strict=True):
            mark = "yes" if scheme in criteria.pareto else ""
            if scheme == criteria.recommended:
                mark += " (recommended)"
            lines.append(
                f"| {scheme.label} | {criteria.value(scheme, 'q_paper'):.4e} | "
                f"{statics.peak_torque:.1f} | {statics.rms_torque:.1f} | "
                f"{statics.min_singularity_margin:.2e} | {statics.min_transmission:.3f} | "
                f"{mark} |")
        lines += ["", *_findings(traj, criteria), ""]
    return [*lines, "Per candidate and trajectory, every criterion and each actuator's peak "
            "load: `<trajectory>_physics.csv`; the trade-offs: `<trajectory>_pareto.png`.", ""]


def _findings(traj: str, criteria: CriteriaResult) -> list[str]:
    torque = criteria.values[:, criteria.criteria.index("peak_torque")]
    paper = PAPER_TABLE1.get(traj)
    lines = [
        f"- Best by Q: {' = '.join(s.label for s in criteria.best('q_paper'))}; lowest peak "
        f"torque: {' = '.join(s.label for s in criteria.best('peak_torque'))} "
        f"({torque.min():.1f} N m, against {torque.max():.1f} N m for the worst candidate); "
        f"largest margin: {' = '.join(s.label for s in criteria.best('singularity_margin'))}.",
        f"- Pareto set: {len(criteria.pareto)} of {len(criteria.candidates)} candidates; "
        f"recommended: {criteria.recommended.label}.",
    ]
    if paper is not None and paper in criteria.candidates:
        rank = criteria.rank_of(paper, "peak_torque")
        lines.append(
            f"- The paper's scheme for {traj} ({paper.label}) needs a peak torque of "
            f"{criteria.value(paper, 'peak_torque'):.1f} N m (rank {rank} of "
            f"{len(criteria.candidates)}) and is {'' if paper in criteria.pareto else 'not '}"
            "in the Pareto set.")
    return lines
