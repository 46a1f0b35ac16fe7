"""The paper study's CSV tables: schemes, Table 1, Q and physics per candidate, seeds, paths."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from dualarm_opt.paper.physics import reference_criteria
from dualarm_opt.paper.published import (
    PAPER_TABLE1,
    paper_table2,
)
from dualarm_opt.schemes import InputScheme, SchemeEnumeration
from dualarm_opt.selection import SelectionResult, SolverSelection
from dualarm_opt.solvers import TrajectoryIKResult
from dualarm_opt.units import unit_suffix


def scheme_rows(enumeration: SchemeEnumeration,
                 schemes: Sequence[InputScheme]) -> list[dict[str, Any]]:
    """One row per balanced scheme: joints, labels, score, conditioning, candidate, in Table 2."""
    paper = set(paper_table2())
    return [{"number": k + 1, "joints": s.joints_text, "labels": s.label,
             "score": s.score, "conditioning": enumeration.conditioning[s],
             "in_paper_table2": s in paper}
            for k, s in enumerate(schemes)]


def joint_rows(q_rad: np.ndarray) -> list[dict[str, Any]]:
    """One row per point: its index and every joint's value [rad] (or [mm] for a prismatic one)."""
    return [{"point": i, **{f"q{j + 1}_rad": float(v) for j, v in enumerate(row)}}
            for i, row in enumerate(q_rad)]


def error_rows(ik: TrajectoryIKResult) -> list[dict[str, Any]]:
    """Per point: each arm's pose errors and whether its pose is reached, the closure."""
    return ik.error_rows([f"arm{a + 1}" for a in range(ik.success.shape[1])])


def _best_joints(schemes: Sequence[InputScheme]) -> str:
    return " | ".join(s.joints_text for s in schemes)


def table1_rows(selections: Mapping[str, SelectionResult]) -> list[dict[str, Any]]:
    """Table 1 per trajectory and solver: the best scheme(s), Q, the paper's best and its rank."""
    rows = []
    for traj, result in selections.items():
        paper = PAPER_TABLE1.get(traj)
        for name, selection in result.selections.items():
            study = result.seed_studies.get(name)
            best = result.best_of(name)
            first = study.mean_scores[0] if study else selection.scores[0]
            row: dict[str, Any] = {
                "trajectory": traj, "solver": name,
                "ranking": f"mean of {len(study.runs)} seeds" if study else "single run",
                "best": " = ".join(s.label for s in best), "best_joints": _best_joints(best),
                "tied_at_best": len(best), "Q_rad2_s4": first.q_index,
                "Q_std_over_seeds_rad2_s4": study.q_std[first.scheme] if study else 0.0,
            }
            if paper is not None:
                row["paper_best"] = paper.label
                row["paper_best_rank"] = (study.mean_score_of(paper) if study
                                          else selection.score_of(paper)).rank
            rows.append(row)
    return rows


def selection_rows(result: SelectionResult) -> list[dict[str, Any]]:
    """One row per candidate: joints, score, Q and rank per solver, conditioning.

    For a stochastic solver, Q and rank are those of its first seed, followed
    by the mean and standard deviation of Q over the seeds and the rank by mean.
    """
    rows = []
    checks = {c.scheme: c for c in result.path_checks}
    for scheme in result.candidates:
        row: dict[str, Any] = {"joints": scheme.joints_text, "labels": scheme.label,
                               "score": scheme.score}
        for name, selection in result.selections.items():
            score = selection.score_of(scheme)
            row[f"Q_{name}_rad2_s4"] = score.q_index
            row[f"rank_{name}"] = score.rank
            row[f"tied_{name}"] = len(score.tie_group) - 1
            study = result.seed_studies.get(name)
            if study is not None:
                row[f"Q_{name}_mean_rad2_s4"] = study.mean_score_of(scheme).q_index
                row[f"Q_{name}_std_rad2_s4"] = study.q_std[scheme]
                row[f"rank_{name}_mean"] = study.mean_score_of(scheme).rank
        row["worst_conditioning"] = checks[scheme].worst_conditioning
        row["valid_along_path"] = checks[scheme].valid_everywhere
        rows.append(row)
    return rows


def physics_rows(result: SelectionResult) -> list[dict[str, Any]]:
    """One row per candidate: every criterion, the rms load, transmission and power, Pareto."""
    solver = result.reference.solver
    criteria = reference_criteria(result)
    rows = []
    for scheme, statics in zip(criteria.candidates, criteria.statics, strict=True):
        row: dict[str, Any] = {"joints": scheme.joints_text,
                               "labels": scheme.label, "solver": solver}
        for name in criteria.criteria:
            row[f"{name}_{unit_suffix(criteria.unit(name))}"] = criteria.value(scheme, name)
        row["rms_torque_N_m"] = statics.rms_torque
        row["min_transmission"] = statics.min_transmission
        row["peak_speed_rad_s"] = statics.peak_speed
        row["peak_power_W"] = statics.peak_power
        for k, peak in enumerate(statics.peak_torque_per_actuator):
            row[f"peak_torque_actuator{k + 1}_N_m"] = float(peak)
        row["pareto"] = scheme in criteria.pareto
        row["recommended"] = scheme == criteria.recommended
        rows.append(row)
    return rows


def best_labels(selection: SolverSelection) -> str:
    """The best scheme(s) as paper labels, ties joined by ' = '."""
    return " = ".join(s.label for s in selection.best)


def seed_rows(runs: Sequence[SolverSelection]) -> list[dict[str, Any]]:
    """One row per seed of a stochastic solver: its best scheme(s) and their Q."""
    return [{"seed": run.seed, "best": best_labels(run), "best_joints": _best_joints(run.best),
             "Q_rad2_s4": run.scores[0].q_index} for run in runs]

