"""The paper study's section "Dynamics": the candidates' actuator forces with masses and motors.

The paper gives no masses; the model's stated mass model (aluminium tubes,
wrist point masses: ``docs/model.md``) and motors of
:data:`~dualarm_opt.paper.physics.PAPER_MOTORS` on every actuated joint give
each candidate's actuator forces along each trajectory, under the exact
solver's path, with the payload of the section "Beyond the paper"
(:func:`~dualarm_opt.paper.physics.scheme_forces`). The section sets the
dynamic peak and RMS torque beside Q and the static peak torque, names the
best scheme by each, and says in words how closely Q ranks the schemes as
the dynamic RMS torque does (Kendall's tau).
"""

from __future__ import annotations

from collections.abc import Mapping

from dualarm_opt.paper.physics import PAPER_MOTORS, PAPER_PAYLOAD
from dualarm_opt.physics.dynamics import SchemeDynamics
from dualarm_opt.selection import SelectionResult


def agreement(tau: float) -> str:
    """Kendall's tau between two rankings, in words."""
    if tau != tau:  # NaN: one ranking has a single value
        return "cannot be compared (one of them ranks every scheme equal)"
    if tau >= 0.7:
        return "agree closely"
    if tau >= 0.3:
        return "agree in part"
    if tau > -0.3:
        return "hardly agree"
    return "disagree"


def dynamics_section(selections: Mapping[str, SelectionResult],
                     forces: Mapping[str, list[SchemeDynamics]]) -> list[str]:
    """The report's section "Dynamics", as lines, from :func:`.scheme_forces`' ``forces``."""
    from scipy.stats import kendalltau  # 0.3 s to import: only for the report

    lines = ["## Dynamics: actuator forces with the links' masses and motors", "",
             f"The links carry the stated mass model (docs: *Model*; 34.3 kg per arm), every "
             f"actuated joint a {PAPER_MOTORS.mass_kg:g} kg motor on its parent link, and the "
             f"platform the {PAPER_PAYLOAD.mass_kg:g} kg payload; the forces follow the exact "
             "solver's path at the trajectory's constant speed (docs: *Selection on physics*, "
             "Dynamics). Dynamic RMS torque is the largest RMS over the 8 actuators.", ""]
    for traj, result in selections.items():
        criteria = result.reference.criteria
        rows = forces[traj]
        lines += [f"### Trajectory {traj}", "",
                  "| scheme | Q [rad²/s⁴] | static peak [N m] | dynamic peak [N m] "
                  "| dynamic RMS [N m] | energy [J] |", "|---|---|---|---|---|---|"]
        q = [criteria.value(s, "q_paper") for s in result.candidates] if criteria else []
        for k, dyn in enumerate(rows):
            static = criteria.value(dyn.scheme, "peak_torque") if criteria else float("nan")
            lines.append(f"| {dyn.scheme.label} | {q[k]:.4e} | {static:.1f} | "
                         f"{dyn.peak_torque:.1f} | {dyn.rms_torque:.1f} | {dyn.energy_j:.1f} |")
        by_rms = min(rows, key=lambda d: d.rms_torque).scheme
        by_peak = min(rows, key=lambda d: d.peak_torque).scheme
        by_q = " = ".join(s.label for s in criteria.best("q_paper")) if criteria else "-"
        tau = float(kendalltau(q, [d.rms_torque for d in rows]).statistic)
        lines += ["", f"- Best by Q: {by_q}; by dynamic RMS torque: {by_rms.label}; by "
                  f"dynamic peak torque: {by_peak.label}.",
                  f"- Q and the dynamic RMS torque {agreement(tau)} on the order of the "
                  f"{len(rows)} candidates (Kendall's tau {tau:.2f}).", ""]
    return lines
