"""JSON and text forms of a selection and of its criteria (``dualarm-opt select``).

Q is in rad^2/s^4 (JSON ``Q_rad2_s4``). Where the candidates actuate
prismatic joints, whose variances are in mm^2/s^4, a candidate's Q (the sum
the ranking takes) is ``Q``, its part over the revolute actuators
``Q_rad2_s4`` and over the prismatic ones ``Q_mm2_s4``. Each criterion's
unit is the result's (:meth:`~dualarm_opt.selection.criteria_result.CriteriaResult.unit`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.mechanism import Mechanism
from dualarm_opt.report.schemes import json_number, left_out_line, scheme_json, scheme_table
from dualarm_opt.schemes import InputScheme
from dualarm_opt.selection import CRITERIA, CriteriaResult, SchemeScore, SelectionResult
from dualarm_opt.units import PRISMATIC_UNITS, REVOLUTE_UNITS, joint_unit, unit_suffix, unit_text

_REVOLUTE_Q = f"Q_{unit_suffix(REVOLUTE_UNITS.variance)}"
_PRISMATIC_Q = f"Q_{unit_suffix(PRISMATIC_UNITS.variance)}"


def _q_json(q: float, scheme: InputScheme, variances: FloatArray,
            joint_units: Sequence[str] | None) -> dict[str, float]:
    """A candidate's Q: ``Q_rad2_s4``; with prismatic actuators (``joint_units``) per kind."""
    if joint_units is None:
        return {_REVOLUTE_Q: q}
    mine = np.asarray(variances)[list(scheme.positions)]
    prismatic = np.array([joint_units[p] == joint_unit(True) for p in scheme.positions])
    return {"Q": q, _REVOLUTE_Q: float(mine[~prismatic].sum()),
            _PRISMATIC_Q: float(mine[prismatic].sum())}


def _score_json(score: SchemeScore, variances: FloatArray,
                joint_units: Sequence[str] | None) -> dict[str, Any]:
    return {**_q_json(score.q_index, score.scheme, variances, joint_units), "rank": score.rank,
            "tied_with": [list(s.joints) for s in score.tied_with]}


def selection_json(result: SelectionResult, mechanism: Mechanism) -> dict[str, Any]:
    """JSON form of a selection: every scheme as joints, labels and names, ties explicit."""

    def js(scheme: InputScheme, **extra: Any) -> dict[str, Any]:
        return scheme_json(scheme, mechanism, **extra)

    checks = {c.scheme: c for c in result.path_checks}
    units = result.joint_units if "prismatic" in result.actuator_kinds else None
    std = "Q_std" if units else f"Q_std_{unit_suffix(REVOLUTE_UNITS.variance)}"
    means = {name: np.mean([run.variances for run in study.runs], axis=0)
             for name, study in result.seed_studies.items()}
    candidates = []
    for scheme in result.candidates:
        per_solver: dict[str, Any] = {}
        for name, selection in result.selections.items():
            per_solver[name] = _score_json(selection.score_of(scheme), selection.variances, units)
            study = result.seed_studies.get(name)
            if study is not None:
                per_solver[name]["seed_mean"] = {
                    **_score_json(study.mean_score_of(scheme), means[name], units),
                    std: study.q_std[scheme]}
        candidates.append(js(
            scheme, worst_conditioning=checks[scheme].worst_conditioning,
            valid_along_path=checks[scheme].valid_everywhere, solvers=per_solver))
    return {
        "trajectory": result.trajectory.name,
        "tie_rtol": result.tie_rtol,
        "candidates": candidates,
        "best": {name: [js(s) for s in sel.best]
                 for name, sel in result.selections.items()},
        "best_agree": result.best_agree,
        "kendall_tau": {f"{a}-{b}": t for (a, b), t in result.kendall_tau.items()},
        "seeds": {name: {"verdict": st.verdict, "stable": st.stable,
                         "mean_best": [js(s) for s in st.mean_best],
                         "lead_is_significant": st.lead_is_significant,
                         "per_seed": [{"seed": r.seed, "best": [js(s) for s in r.best]}
                                      for r in st.runs]}
                  for name, st in result.seed_studies.items()},
        "singular_candidates": [js(s) for s in result.singular_candidates],
        "criteria": {name: criteria_json(sel.criteria, mechanism)
                     for name, sel in result.selections.items() if sel.criteria is not None},
    }


def criteria_json(result: CriteriaResult, mechanism: Mechanism) -> dict[str, Any]:
    """JSON form of a multi-criteria result: values, ranks, Pareto set, recommendation."""
    return {
        "criteria": list(result.criteria),
        "units": {name: result.unit(name) for name in result.criteria},
        "maximised": {name: CRITERIA[name] for name in result.criteria},
        "candidates": [
            {"joints": list(scheme.joints),
             "values": {n: json_number(v) for n, v in zip(result.criteria, row, strict=True)},
             "ranks": {n: result.rank_of(scheme, n) for n in result.criteria},
             "pareto": scheme in result.pareto}
            for scheme, row in zip(result.candidates, result.values, strict=True)],
        "best": {n: [list(s.joints) for s in result.best(n)] for n in result.criteria},
        "pareto": [list(s.joints) for s in result.pareto],
        "recommended": scheme_json(result.recommended, mechanism),
        "rule": result.recommendation.rule,
        "weights": result.weights,
    }


def _recommendation_order(result: CriteriaResult) -> list[int]:
    """The candidates' indices best first by the recommendation's rule."""
    if result.recommendation.scores is not None:
        return [int(i) for i in np.argsort(result.recommendation.scores, kind="stable")]
    return sorted(range(len(result.candidates)), key=lambda i: tuple(
        result.rank_of(result.candidates[i], n) for n in result.criteria))


def _value_text(value: float) -> str:
    """A criterion's value; ``unbounded`` where it is infinite (a singular crossing)."""
    return f"{value:.4g}" if math.isfinite(value) else "unbounded"


def criteria_text(result: CriteriaResult, solver: str, top: int | None = None) -> str:
    """Table of every candidate's criteria (* marks the Pareto set), then the recommendation.

    With ``top``, only the ``top`` best candidates by the recommendation's
    rule, best first.
    """
    rows = (list(range(len(result.candidates))) if top is None
            else _recommendation_order(result)[:top])
    shown = [result.candidates[i] for i in rows]
    extra = {f"{n} [{result.unit(n)}]": [f"{_value_text(result.values[i, k])} "
                                               f"({result.rank_of(result.candidates[i], n)})"
                                               for i in rows]
             for k, n in enumerate(result.criteria)}
    extra["Pareto"] = ["*" if s in result.pareto else "" for s in shown]
    rule = ("weighted sum of the criteria normalised to [0, 1], weights "
            + ", ".join(f"{k} {v:g}" for k, v in (result.weights or {}).items())
            if result.recommendation.rule == "weighted"
            else "lexicographic in the order " + ", ".join(result.criteria))
    best = ("" if top is None else f"; the {len(rows)} best of {len(result.candidates)} by the "
            "recommendation's rule, best first")
    return "\n".join([
        f"Criteria under {solver} along the path (rank in brackets; margins and transmission "
        f"maximised, the rest minimised{best}):", "", scheme_table(shown, extra),
        *left_out_line(len(result.candidates) - len(shown), "candidates",
                       "without --top the table lists every one"), "",
        f"Pareto set under {solver}: {len(result.pareto)} of {len(result.candidates)} schemes",
        f"recommended under {solver} ({rule}): {result.recommended.label}",
    ])


def _q_score(result: SelectionResult, solver: str, scheme: InputScheme) -> SchemeScore:
    """A candidate's Q and rank under ``solver``: its mean over the seeds for a seed study."""
    study = result.seed_studies.get(solver)
    return (result.selections[solver].score_of(scheme) if study is None
            else study.mean_score_of(scheme))


def selection_text(result: SelectionResult, top: int | None = None) -> str:
    """Table of candidates with Q and rank per solver, then the verdicts.

    With ``top``, the tables list only the ``top`` best candidates, best
    first: by Q under the first solver, and the criteria tables by their
    recommendation's rule.
    """
    shown = list(result.candidates)
    if top is not None:
        first = next(iter(result.selections))
        shown = sorted(shown, key=lambda s: _q_score(result, first, s).rank)[:top]
    extra: dict[str, list[str]] = {}
    for name in result.selections:
        study = result.seed_studies.get(name)
        scores = [_q_score(result, name, s) for s in shown]
        if study is None:
            extra[f"Q {name}"] = [f"{sc.q_index:.4e}" for sc in scores]
        else:
            extra[f"Q {name} mean"] = [f"{sc.q_index:.4e}" for sc in scores]
            extra[f"Q {name} std"] = [f"{study.q_std[s]:.1e}" for s in shown]
        extra[f"rank {name}"] = [f"{sc.rank}{'=' if len(sc.tie_group) > 1 else ''}"
                                 for sc in scores]
    checks = {c.scheme: c for c in result.path_checks}
    extra["conditioning"] = [f"{checks[s].worst_conditioning:.2e}" for s in shown]
    averaged = (f", averaged over the seeds for {', '.join(result.seed_studies)}"
                if result.seed_studies else "")
    best = ("" if top is None else f"; the {len(shown)} best of {len(result.candidates)} by Q "
            f"under {next(iter(result.selections))}, best first")
    lines = [f"Trajectory {result.trajectory.name}: Q [{unit_text(result.q_unit)}] per "
             f"candidate{averaged} "
             f"(= marks a tie: within {result.tie_rtol:g} of the larger value{best})", "",
             scheme_table(shown, extra),
             *left_out_line(len(result.candidates) - len(shown), "candidates",
                            "without --top the table lists every one"), ""]
    for name in result.selections:
        study = result.seed_studies.get(name)
        how = "" if study is None else f" by mean Q over {len(study.runs)} seeds"
        lines.append(f"best under {name}{how}: "
                     f"{' = '.join(s.label for s in result.best_of(name))} (arm-points of its "
                     f"joint paths: {result.selections[name].ik.methods_text()})")
    if len(result.selections) > 1:
        lines.append(f"solvers agree on a best scheme (first run of each): "
                     f"{'yes' if result.best_agree else 'no'}")
    for (a, b), tau in result.kendall_tau.items():
        lines.append(f"Kendall tau {a} vs {b}: {tau:.3f}")
    lines += [st.verdict for st in result.seed_studies.values()]
    lines.append(f"candidates singular on the path: {len(result.singular_candidates)}")
    for name, selection in result.selections.items():
        if selection.criteria is not None and selection.criteria.criteria != ("q_paper",):
            lines += ["", criteria_text(selection.criteria, name, top)]
    return "\n".join(lines)

