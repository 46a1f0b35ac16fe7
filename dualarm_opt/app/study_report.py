"""The files of a user's study (:mod:`~dualarm_opt.app.mechanism_study`): report, pictures, data.

- ``report.md``: the study in words and tables, the pictures linked;
- ``robot.png``: the robot at its assembly, the recommended motors marked
  (the designers' beside them);
- ``motion_strip.png`` and ``motion.gif``: the robot along the path,
  coloured by the recommended scheme's actuation margin;
- ``margins.png``: every candidate's margin along the path, the points near
  an actuation singularity marked;
- ``schemes.json`` (mobility, valid schemes, the designers' verdict),
  ``path.csv`` (every joint along the path), ``selection.json`` and
  ``selection.csv`` (the candidates' figures), ``study.json`` (the
  recommendation and why), and with a ``[design]`` table ``design.json``
  (the recommended scheme's optimised geometry, as ``dualarm-opt design``
  writes it).
"""

from __future__ import annotations

import json
from collections.abc import Callable
from functools import partial
from typing import TYPE_CHECKING, Any

import numpy as np
from scipy.stats import rankdata

from dualarm_opt.app.mechanism_study import MechanismStudy
from dualarm_opt.arrays import FloatArray
from dualarm_opt.mechanism.parameters import mechanism_parameters
from dualarm_opt.mechanism.visuals import mechanism_visuals
from dualarm_opt.outputs import csv_text
from dualarm_opt.report.design import design_json, design_text
from dualarm_opt.report.tree import (
    output_path_json,
    output_path_rows,
    tree_schemes_json,
    tree_selection_json,
)
from dualarm_opt.selection.tree_selection import TreeCandidate

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def _names(study: MechanismStudy, joints: tuple[int, ...]) -> str:
    return ", ".join(study.tree.joint_names[j] for j in joints)


def _numbers(joints: tuple[int, ...]) -> str:
    """The joints' numbers as the drawings and the joint table show them (1-based)."""
    return " ".join(str(j + 1) for j in joints)


def joint_table(study: MechanismStudy) -> list[str]:
    """The joints by number: name, group, kind, and whose motor each carries."""
    best, designers = study.best.joints, study.schemes.designers
    marked = () if designers is None else designers.joints
    lines = ["| # | joint | group | kind | motor |", "|---|---|---|---|---|"]
    for j, name in enumerate(study.tree.joint_names):
        whose = [w for w, on in (("recommended", j in best), ("designers'", j in marked)) if on]
        kind = "prismatic" if study.tree.prismatic[j] else "revolute"
        lines.append(f"| {j + 1} | {name} | {study.tree.groups[j]} | {kind} | "
                     f"{', '.join(whose)} |")
    return lines


#: Figures within this relative distance (of the criterion's largest) tie in the ranks.
RANK_TIE_RTOL = 1e-9


def _rank(values: list[float]) -> FloatArray:
    """Ranks, 1 the smallest; values within :data:`RANK_TIE_RTOL` share the smallest rank."""
    array = np.asarray(values, dtype=float)
    scale = float(np.abs(array).max(initial=0.0)) or 1.0
    return np.asarray(rankdata(np.round(array / (scale * RANK_TIE_RTOL)), method="min"))


def criterion_ranks(study: MechanismStudy) -> dict[str, FloatArray]:
    """Each candidate's rank (1 the best, ties sharing the smallest) under each criterion.

    Q and the peak loads rank the smallest first, the margin and the
    transmission the largest; the other solvers' Q as ``q_index_<solver>``.
    Figures within :data:`RANK_TIE_RTOL` of each other tie.
    """
    ranking = study.ranking
    values = {"q_index": [c.q_index for c in ranking],
              "peak_torque_nm": [c.peak_torque_nm for c in ranking],
              "peak_force_n": [c.peak_force_n for c in ranking],
              "min_margin": [-c.min_margin for c in ranking]}
    if ranking and ranking[0].min_transmission is not None:
        values["min_transmission"] = [-(c.min_transmission or 0.0) for c in ranking]
    values.update({f"q_index_{check.solver}": list(check.q_index) for check in study.checks})
    return {k: _rank(v) for k, v in values.items()}


def candidate_table(study: MechanismStudy) -> list[str]:
    """The candidates in the ranking's order, each figure with its rank under it (brackets)."""
    ranks = criterion_ranks(study)
    others = [check.solver for check in study.checks]
    lines = ["The candidates, ranked: Q the actuated joints' summed acceleration variance "
             "[rad²/s⁴, mm²/s⁴] under each solver of the path, the peak motor torque [N m] "
             "and force [N], the smallest actuation margin and transmission along the path "
             "(dimensionless; 0 at an actuation singularity), the steps of the path over "
             "which a candidate crosses one; each figure's rank among the candidates in "
             "brackets.", "",
             f"| # | motors | Q ({study.spec.solvers[0]}) | "
             + "".join(f"Q ({name}) | " for name in others)
             + "peak N m | peak N | margin | transmission | crosses a singularity | Pareto |",
             "|---" * (9 + len(others)) + "|"]
    for i, c in enumerate(study.ranking):
        mark = " (designers')" if c.designers else ""
        cells = [f"{i + 1}", f"{_numbers(c.joints)}{mark}",
                 f"{c.q_index:.4g} ({ranks['q_index'][i]:.0f})",
                 *[f"{check.q_index[i]:.4g} ({ranks[f'q_index_{check.solver}'][i]:.0f})"
                   for check in study.checks],
                 f"{c.peak_torque_nm:.4g} ({ranks['peak_torque_nm'][i]:.0f})",
                 f"{c.peak_force_n:.4g} ({ranks['peak_force_n'][i]:.0f})",
                 f"{c.min_margin:.3f} ({ranks['min_margin'][i]:.0f})",
                 "-" if c.min_transmission is None else
                 f"{c.min_transmission:.3f} ({ranks['min_transmission'][i]:.0f})",
                 _crossings(study, c), "yes" if c.pareto else ""]
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def _crossings(study: MechanismStudy, candidate: TreeCandidate) -> str:
    """When a candidate crosses an actuation singularity: the steps' times [s]."""
    times = study.path.trajectory.times_s
    return ", ".join(f"{times[k]:.3g}-{times[k + 1]:.3g} s" for k in candidate.crossings)


def _solver_lines(study: MechanismStudy) -> list[str]:
    ranks = criterion_ranks(study)
    lines = []
    for check in study.checks:
        same = bool(np.array_equal(ranks[f"q_index_{check.solver}"], ranks["q_index"]))
        lines += ["", f"Under {check.solver} the path differs from {study.spec.solvers[0]}'s by "
                  f"at most {check.largest_gap:.1e} rad (or mm); the candidates' order by Q is "
                  + ("the same (to the ties of the ranks)." if same else "not the same.")]
    return lines


def motor_table(study: MechanismStudy) -> list[str]:
    """The recommended scheme's motors: each one's peak and RMS load along the path."""
    best = study.best
    lines = ["| # | motor | peak | RMS | unit |", "|---|---|---|---|---|"]
    for j, peak, rms in zip(best.joints, best.motor_peaks, best.motor_rms, strict=True):
        unit = "N" if study.tree.prismatic[j] else "N m"
        lines.append(f"| {j + 1} | {study.tree.joint_names[j]} | {peak:.4g} | {rms:.4g} | "
                     f"{unit} |")
    return lines


def recommendation_json(study: MechanismStudy) -> dict[str, Any]:
    """``study.json``: the recommended scheme, its figures and why it was chosen."""
    best = study.best
    designers = study.schemes.designers
    return {
        "mechanism": study.tree.name, "mode": study.schemes.mode,
        "trajectory": study.spec.trajectory, "payload_kg": study.spec.payload_kg,
        "motor_mass_kg": study.spec.motor_mass_kg,
        "rotor_inertia_kg_m2": study.spec.rotor_inertia_kg_m2,
        "recommended": {"joints": [study.tree.joint_names[j] for j in best.joints],
                        "numbers": [j + 1 for j in best.joints],
                        "q_index": best.q_index, "peak_torque_nm": best.peak_torque_nm,
                        "peak_force_n": best.peak_force_n, "min_margin": best.min_margin,
                        "min_transmission": best.min_transmission,
                        "motor_peaks": best.motor_peaks.tolist(),
                        "motor_rms": best.motor_rms.tolist(),
                        "pareto": best.pareto, "designers": best.designers},
        "why": _why(study, best),
        "designers": None if designers is None else {
            "joints": [study.tree.joint_names[j] for j in designers.joints],
            "valid": designers.valid,
            "place_in_selection": next((i + 1 for i, c in enumerate(study.ranking)
                                        if c.designers), None)},
        "candidates": len(study.ranking),
        "design": None if study.design is None else study.design.result.parameters,
        "solvers": list(study.spec.solvers),
        "checks": [{"solver": check.solver, "largest_gap": check.largest_gap,
                    "q_index": check.q_index.tolist()} for check in study.checks],
    }


def _why(study: MechanismStudy, best: TreeCandidate) -> str:
    bounded = sum(c.bounded for c in study.ranking)
    if not bounded and study.spec.weights is None:
        return ("the smallest Q of the candidates, none of which keeps its actuation margin above "
                "the near-singularity threshold along the path: every one nears an actuation "
                "singularity, and its loads are unbounded there")
    if study.spec.weights is not None:
        weights = ", ".join(f"{k} {v:g}" for k, v in study.spec.weights.items())
        return (f"the smallest weighted sum of the criteria, each normalised to [0, 1] over "
                f"the {len(study.ranking)} candidates (weights {weights}); "
                + ("on the Pareto set" if best.pareto else "not on the Pareto set"))
    return (f"the smallest Q (the actuated joints' summed acceleration variance, the paper's "
            f"criterion) of the {bounded} candidates whose actuation margin stays above the "
            f"near-singularity threshold along the path, never crossing a singularity; "
            + ("on the Pareto set of Q, peak loads and margin" if best.pareto else
               "not on the Pareto set: another candidate is no worse on every figure"))


def selection_rows(study: MechanismStudy) -> list[dict[str, Any]]:
    """``selection.csv``: one row per candidate, best first, its rank under each criterion."""
    ranks = criterion_ranks(study)
    rows = []
    for i, c in enumerate(study.ranking):
        row = {"rank": i + 1, "joints": _names(study, c.joints), "designers": c.designers,
               "q_index": c.q_index, "peak_torque_nm": c.peak_torque_nm,
               "peak_force_n": c.peak_force_n, "min_margin": c.min_margin,
               "min_transmission": c.min_transmission, "crossings": len(c.crossings),
               "pareto": c.pareto,
               **{f"q_index_{check.solver}": float(check.q_index[i]) for check in study.checks},
               **{f"rank_{name}": int(values[i]) for name, values in ranks.items()}}
        rows.append(row)
    return rows


def report_text(study: MechanismStudy, title: str | None = None, level: int = 1) -> str:
    """``report.md``: the study for a reader who did not run it.

    ``title`` (default "Actuation study: NAME") heads it at the markdown
    heading ``level``, its sections one level below.
    """
    head, sub = "#" * level, "#" * (level + 1)
    tree, analysis = study.tree, study.schemes.analysis
    best = study.best
    gaps = study.assembly.gaps
    lines = [f"{head} {title or f'Actuation study: {tree.name}'}", "",
             f"{tree.n_joints} joints, {len(tree.loops)} loop closures, output frames "
             f"{', '.join(tree.output_frames) or 'none'}. The loops close to "
             f"{gaps.worst_mm:.1e} mm and {gaps.worst_rad:.1e} rad at the configuration "
             "studied (the file's pose assembled, or the home).", "",
             "![the robot, the recommended motors in red](robot.png)", "",
             "The joints by number (the drawings' numbers):", "", *joint_table(study), "",
             f"{sub} Mobility and valid schemes", "",
             f"At the configuration `{study.spec.configuration}`:" if study.spec.configuration
             else "At the configuration studied:", "",
             f"- closure rank {analysis.closure_rank} of {analysis.closure_rows} rows: "
             f"mobility {analysis.mobility}"]
    if analysis.output_mobility is not None:
        lines.append(f"- output mobility {analysis.output_mobility}, idle motions "
                     f"{analysis.idle}")
    count = study.schemes.count
    counted = (f"{count.exact:,}" if count.exact is not None else
               f"about {count.estimate.estimate:,.0f}" if count.estimate else "?")
    lines += [f"- mode `{study.schemes.mode}`: {analysis.actuators(study.schemes.mode)} "
              f"motors; {counted} valid schemes of {count.candidates:,} candidate sets"]
    designers = study.schemes.designers
    if designers is not None:
        verdict = "valid" if designers.valid else f"not valid ({designers.reason})"
        lines.append(f"- the designers' motors ({_names(study, designers.joints)}): {verdict}")
    lines += ["", f"{sub} Along the path", "",
              f"`{study.spec.trajectory}`: {len(study.solution.q)} points over "
              f"{study.path.trajectory.times_s[-1]:.3g} s, loops within "
              f"{study.solution.loop_gap_mm.max():.1e} mm, the output within "
              f"{study.solution.output_error_mm.max():.1e} mm of its targets; payload "
              f"{study.spec.payload_kg:g} kg; motors of {study.spec.motor_mass_kg:g} kg each "
              f"(rotor {study.spec.rotor_inertia_kg_m2:g} kg m²) on each scheme's joints.",
              "",
              "![the motion, coloured by the recommended scheme's margin](motion_strip.png)",
              "", *candidate_table(study), *_solver_lines(study),
              "", "![the candidates' margins and transmission along the path](margins.png)", "",
              f"{sub} Recommendation", "", f"**{_names(study, best.joints)}** (joints "
              f"{_numbers(best.joints)}): {_why(study, best)}.", "",
              "Its motors' loads along the path:", "", *motor_table(study), ""]
    if study.spec.animation:
        lines += ["The motion animated: [motion.gif](motion.gif).", ""]
    if study.design is not None:
        lines += [f"{sub} Optimised geometry", "", *design_lines(study)]
    return "\n".join(lines)


def design_lines(study: MechanismStudy) -> list[str]:
    """The recommended scheme's optimised geometry: each parameter, then the optimum's figures."""
    assert study.design is not None and study.spec.design is not None
    result, spec = study.design.result, study.spec.design
    own = mechanism_parameters(spec.mechanism)
    lines = [f"The recommended scheme's design parameters, optimised along the path by one "
             f"CasADi NLP ({spec.starts} starts, objective `{spec.objective}`; "
             "[design.json](design.json)):", "",
             "| parameter | lower | upper | own design | optimum |", "|---|---|---|---|---|"]
    for name, (lower, upper) in spec.parameters.items():
        lines.append(f"| {name} | {lower:g} | {upper:g} | {own[name]:g} | "
                     f"{result.parameters[name]:.4g} |")
    loads = ("" if spec.objective == "q_paper" else
             f" The design's `{spec.objective}` is the static load of the payload, without the "
             "motors' masses and the dynamics of the table above.")
    return [*lines, "", *[f"- {line}" for line in design_text(result)], "",
            f"The optimum is the recommended scheme's, for the path `{study.spec.trajectory}`."
            + loads, ""]


#: Every file a study may write (``motion.gif`` only with ``animation``, ``design.json``
#: only with ``[design]``).
STUDY_FILES = ("report.md", "robot.png", "motion_strip.png", "margins.png", "schemes.json",
               "path.csv", "path.json", "selection.json", "selection.csv", "study.json",
               "motion.gif", "design.json")


def study_data(study: MechanismStudy) -> dict[str, str]:
    """Every text file of the study by name (module docstring): the report and the data."""
    tree = study.tree
    files = {
        "report.md": report_text(study),
        "schemes.json": json.dumps(tree_schemes_json(tree, study.assembly, study.schemes),
                                   indent=2) + "\n",
        "path.csv": csv_text(output_path_rows(tree, study.path, study.solution)),
        "path.json": json.dumps(output_path_json(tree, study.path, study.solution),
                                indent=2) + "\n",
        "selection.json": json.dumps(tree_selection_json(tree, study.schemes.mode,
                                                         study.ranking), indent=2) + "\n",
        "selection.csv": csv_text(selection_rows(study)),
        "study.json": json.dumps(recommendation_json(study), indent=2) + "\n",
    }
    if study.design is not None:
        files["design.json"] = json.dumps(design_json(study.design.result), indent=2) + "\n"
    return files


def study_pictures(study: MechanismStudy) -> dict[str, Callable[[], Figure | bytes]]:
    """Every picture of the study by name, each to draw (the animation first, the slowest)."""
    from dualarm_opt.figures.margins import plot_margins  # matplotlib: only pictures need it
    from dualarm_opt.figures.robot import motion_gif, plot_motion, plot_robot, robot_drawing

    tree, best = study.tree, study.best
    designers = study.schemes.designers
    marked = () if designers is None else designers.joints
    title = f"{tree.name}: recommended motors (red) on joints {_numbers(best.joints)}"
    visuals = mechanism_visuals(tree.visuals) if study.spec.meshes else None
    drawing = robot_drawing(tree, study.assembly.configuration, best.joints, marked, visuals)
    poses = [robot_drawing(tree, q, best.joints, marked) for q in study.solution.q]
    margins = study.margins[study.recommended]
    shown = study.ranking[:5]
    labels = [f"{i}. joints {_numbers(c.joints)}" for i, c in enumerate(shown, 1)]
    transmissions = (None if shown[0].transmissions is None else
                     np.array([c.transmissions for c in shown]))
    pictures: dict[str, Callable[[], Figure | bytes]] = {}
    if study.spec.animation:
        pictures["motion.gif"] = partial(motion_gif, poses, list(np.asarray(margins)), title)
    pictures.update({
        "robot.png": partial(plot_robot, drawing, title),
        "motion_strip.png": partial(plot_motion, poses, margins, title, study.spec.frames),
        "margins.png": partial(plot_margins, study.path.trajectory.times_s, study.margins[:5],
                               labels, f"{tree.name}: the best candidates along the path",
                               transmissions, [c.crossings for c in shown]),
    })
    return pictures


def study_files(study: MechanismStudy) -> dict[str, str | bytes]:
    """Every file of the study by name (module docstring), pictures drawn."""
    from dualarm_opt.figures.saving import file_bytes

    files: dict[str, str | bytes] = dict(study_data(study))
    files.update({name: file_bytes(draw()) for name, draw in study_pictures(study).items()})
    return files
