"""The paper study's report, ``report.md``, as a whole.

Its summary and glossary, the sections on the paper's own results (input
schemes, inverse kinematics, Table 1), those beyond the paper
(:mod:`~dualarm_opt.paper.report.beyond`, :mod:`~dualarm_opt.paper.report.dynamics`),
the deviations from the paper and the run.
"""

from __future__ import annotations

import platform
from collections.abc import Mapping, Sequence
from importlib import metadata
from typing import Any

from dualarm_opt.paper.published import (
    DEVIATIONS,
    PAPER_BALANCED_COUNT,
    PAPER_CANDIDATE_COUNT,
    PAPER_ERROR_CLAIM_MM,
    PAPER_RANK6_COUNT,
    PAPER_TABLE1,
    paper_table2,
)
from dualarm_opt.paper.report.beyond import beyond_section, tie_rule
from dualarm_opt.paper.tables import best_labels, table1_rows
from dualarm_opt.schemes import SchemeEnumeration
from dualarm_opt.selection import SelectionResult
from dualarm_opt.solvers import is_stochastic

#: Terms of the report, defined once at its top.
GLOSSARY = (
    "**Passive set**: the 6 joints left unactuated; the other 8 carry actuators.",
    "**Rank 6**: the passive joints' twists span all 6 dimensions, so locking the 8 "
    "actuators leaves the platform no motion: the scheme is valid.",
    "**Balanced**: 4 actuators on each arm (the paper's first principle).",
    "**Score**: closeness to the base, 10, 8, 6, 4, 2, 2, 2 points for joints 1-7 of each "
    "arm, summed over the actuated joints; candidates score 44 or more.",
    "**Q**: the sum, over a scheme's 8 actuated joints, of the sample variance of the "
    "joint's acceleration along the trajectory [rad²/s⁴] (eq. 15); smaller is smoother.",
    "**S11-S27**: joint j of arm i is S_ij; joints 1-7 are S11-S17 and 8-14 are S21-S27.",
    "**Conditioning**: smallest singular value of the passive joints' scaled twists over "
    "the largest of all 14; 0 means the scheme is singular there.",
    "**Closure gap**: distance between the platform centres implied by arm 1 and by arm 2; "
    "0 when the two arms hold one rigid object.",
)


def _versions() -> str:
    names = ("dualarm_opt", "numpy", "scipy", "casadi", "pyswarms", "cvxpy", "matplotlib")
    found = []
    for name in names:
        try:
            found.append(f"{name} {metadata.version(name)}")
        except metadata.PackageNotFoundError:
            found.append(f"{name} (not installed)")
    return f"Python {platform.python_version()}; " + ", ".join(found)


def _best_text(result: SelectionResult, name: str) -> str:
    best = " = ".join(s.label for s in result.best_of(name))
    study = result.seed_studies.get(name)
    return best if study is None else f"{best} (mean of {len(study.runs)} seeds)"


def _best_sets(selections: Mapping[str, SelectionResult], name: str) -> list[frozenset[Any]]:
    return [frozenset(result.best_of(name)) for result in selections.values()]


def _ik_extremes(selections: Mapping[str, SelectionResult], name: str) -> dict[str, float]:
    iks = [r.selections[name].ik for r in selections.values()]
    return {"position": max(float(ik.position_error_mm.max()) for ik in iks),
            "orientation": max(float(ik.orientation_error_rad.max()) for ik in iks),
            "gap": max(float(ik.closure_gap_mm.max()) for ik in iks),
            "reached": sum(int(ik.success.sum()) for ik in iks),
            "total": sum(int(ik.success.size) for ik in iks)}


def _report_summary(enumeration: SchemeEnumeration,
                    selections: Mapping[str, SelectionResult]) -> list[str]:
    matches = enumeration.balanced == paper_table2()
    names = list(next(iter(selections.values())).selections)
    lines = [
        "## Summary of findings", "",
        "| claim | paper | this run |", "|---|---|---|",
        f"| rank-6 passive sets of 3003 | {PAPER_RANK6_COUNT} | {enumeration.valid_count} |",
        f"| balanced schemes (Table 2) | {PAPER_BALANCED_COUNT} | {len(enumeration.balanced)}"
        f"{', every row and score identical' if matches else ', rows differ (see Table 2)'} |",
        f"| candidates (score >= 44) | {PAPER_CANDIDATE_COUNT} | {len(enumeration.candidates)} |",
    ]
    for traj, result in selections.items():
        best = "; ".join(f"{n}: {_best_text(result, n)}" for n in names)
        lines.append(f"| Table 1, {traj} | {PAPER_TABLE1[traj].label} | {best} |")
    for name in names:
        ext = _ik_extremes(selections, name)
        claim = f"{PAPER_ERROR_CLAIM_MM:g} mm" if name == "pso" else "(not in the paper)"
        lines.append(
            f"| IK accuracy, {name} | {claim} | position error up to "
            f"{ext['position']:.2e} mm, orientation up to {ext['orientation']:.2e} rad, closure "
            f"gap up to {ext['gap']:.2e} mm; pose reached at {ext['reached']} of {ext['total']} "
            "arm-points |")
    changes = "; ".join(f"{n}: {_changes_best(selections, n)}" for n in names)
    lines += [f"| the trajectory changes the best scheme | yes | {changes} |", ""]
    lines += [_rank6_note(enumeration, matches), ""]
    lines += _conclusion(selections, names)
    return lines


def _changes_best(selections: Mapping[str, SelectionResult], name: str) -> str:
    """Whether ``name``'s best scheme changes with the trajectory, as the data show it.

    A stochastic solver's seed-mean best that differs between the trajectories
    but leads the next scheme by less than the seed spread on one of them does
    not show a change: the report calls that choice solver noise.
    """
    if len(set(_best_sets(selections, name))) == 1:
        return "no"
    noisy = [t for t, r in selections.items()
             if name in r.seed_studies and not r.seed_studies[name].lead_is_significant]
    if not noisy:
        return "yes"
    return (f"not shown (its mean-Q best differs, but leads by less than the seed spread on "
            f"{' and '.join(noisy)}: solver noise, below)")


def _rank6_note(enumeration: SchemeEnumeration, matches: bool) -> str:
    """Why this run's count of rank-6 sets differs from the paper's, if it does."""
    found, balanced = enumeration.valid_count, len(enumeration.balanced)
    if found == PAPER_RANK6_COUNT:
        return f"The {found} rank-6 passive sets equal the paper's count."
    head = (f"**Why {found} rank-6 sets and not {PAPER_RANK6_COUNT}:** the count depends on "
            "the configuration; this run counts at the initial configuration of the "
            "deviations below (all parallelogram sides parallel, so a limb's three "
            "parallelogram twists coincide; in the paper's eqs. (1)-(2) they are distinct)")
    if not matches:
        return f"{head}, where the balanced schemes differ from Table 2 too (see Table 2)."
    gap = abs(PAPER_RANK6_COUNT - found)
    return (f"{head}, where the {balanced} balanced schemes equal Table 2 row by row, so the "
            f"{gap} sets {'it lacks' if found < PAPER_RANK6_COUNT else 'it adds'} are "
            f"unbalanced ones ({found - balanced} here, "
            f"{PAPER_RANK6_COUNT - PAPER_BALANCED_COUNT} implied by the paper), which the "
            "paper does not list (docs: *Model*, Deviations 5 and 6).")


def _conclusion(selections: Mapping[str, SelectionResult], names: Sequence[str]) -> list[str]:
    exact = [n for n in names if not is_stochastic(n)]
    lines = []
    z0, z1000 = PAPER_TABLE1["z0"], PAPER_TABLE1["z1000"]
    for name in exact:
        same = len(set(_best_sets(selections, name))) == 1
        tie = all(z1000 in r.selections[name].score_of(z0).tied_with for r in selections.values())
        ranks = ", ".join(f"{t}: {r.selections[name].score_of(z0).rank} of "
                          f"{len(r.candidates)}" for t, r in selections.items())
        lines.append(
            f"**Conclusion under {name} (exact IK).** "
            + ("The same scheme wins both trajectories, so the trajectory does not change the "
               "best scheme. " if same else "The best scheme differs between the trajectories. ")
            + ("The paper's two best schemes tie on both trajectories (they differ only by "
               "t6 against t7, whose accelerations vanish when the platform keeps its "
               "orientation) " if tie else "The paper's two best schemes do not tie ")
            + f"and rank {ranks}.")
    for name in (n for n in names if is_stochastic(n)):
        lines.append(f"**Under {name}**: " + " ".join(
            f"{t}: {r.seed_studies[name].verdict}." for t, r in selections.items()
            if name in r.seed_studies))
    return [*lines, ""]


def _report_schemes(enumeration: SchemeEnumeration) -> list[str]:
    paper = paper_table2()
    lines = [
        "## Input schemes (screw theory, section 2.1)", "",
        "### Table 2: balanced schemes (candidates marked *)", "",
        "| # | actuated joints | labels | score | conditioning | matches the paper's row |",
        "|---|---|---|---|---|---|",
    ]
    for k, s in enumerate(enumeration.balanced):
        match = k < len(paper) and paper[k] == s
        lines.append(
            f"| {k + 1}{'*' if s in enumeration.candidates else ''} | "
            f"{s.joints_text} | {s.label} | {s.score} | "
            f"{enumeration.conditioning[s]:.3e} | {'yes' if match else 'no'} |")
    return [*lines, "", "The same in `table2.csv`; the candidates alone in `candidates.csv`.", ""]


def _report_ik(selections: Mapping[str, SelectionResult]) -> list[str]:
    lines = [
        "## Inverse kinematics (section 2.2)", "",
        f"The paper reports errors of order {PAPER_ERROR_CLAIM_MM:g} mm for its PSO. Errors are "
        "measured on the true FK; *pose reached* means both the position and the geodesic "
        "orientation error are within the solver's tolerances. The closure gap is the distance "
        "between the platform centres implied by arm 1 and by arm 2 (and the angle between "
        "their platform orientations): a rigid object needs both to be 0.", "",
        "| trajectory | solver | max position error [mm] | max orientation error [rad] "
        "| max platform error vs planned [mm] | max closure gap [mm] | max closure angle [rad] "
        "| pose reached (arm-points) | arm-points by method | total solve time [s] |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for traj, result in selections.items():
        for name, selection in result.selections.items():
            ik = selection.ik
            lines.append(
                f"| {traj} | {name} | {ik.position_error_mm.max():.3e} | "
                f"{ik.orientation_error_rad.max():.3e} | {ik.platform_error_mm.max():.3e} | "
                f"{ik.closure_gap_mm.max():.3e} | {ik.closure_angle_rad.max():.3e} | "
                f"{int(ik.success.sum())} of {ik.success.size} | {ik.methods_text()} | "
                f"{ik.solve_time_s.sum():.3f} |")
    lines.append("")
    if any(not s.ik.pins_orientation for r in selections.values() for s in r.selections.values()):
        lines += ["The paper's PSO objective (eq. 12) constrains only three entries of R and "
                  "weighs orientation no more than continuity, so it does not pin the "
                  "orientation: its joint paths are used for selection as the paper did, but "
                  "they do not hold the object rigidly (see the closure gap).", ""]
    return [*lines, "Joint angles: `<trajectory>_joints_<solver>.csv`; errors and closure per "
            "point: `<trajectory>_errors_<solver>.csv`; planned vs solved: "
            "`<trajectory>_fig4_planned_vs_solved.png`; joint curves (Figs. 6-9): "
            "`<trajectory>_motion_<solver>_arm<n>.png`; the robot at the start, middle and end: "
            "`<trajectory>_robot.png`.", ""]


def _report_table1(selections: Mapping[str, SelectionResult]) -> list[str]:
    lines = ["## Best schemes (Table 1, section 3)", "",
             "For a stochastic solver the ranking is by Q averaged over the seeds; the spread "
             "is the standard deviation over seeds.", "",
             "| trajectory | solver | ranking | best (ties joined by =) | Q [rad²/s⁴] "
             "| paper's best | its rank here |", "|---|---|---|---|---|---|---|"]
    for row in table1_rows(selections):
        q = f"{row['Q_rad2_s4']:.4e}"
        if row["ranking"] != "single run":
            q += f" +- {row['Q_std_over_seeds_rad2_s4']:.1e}"
        lines.append(f"| {row['trajectory']} | {row['solver']} | {row['ranking']} | "
                     f"{row['best']} | {q} | {row['paper_best']} | {row['paper_best_rank']} |")
    lines.append("")
    z0, z1000 = PAPER_TABLE1["z0"], PAPER_TABLE1["z1000"]
    for traj, result in selections.items():
        agree = "agree" if result.best_agree else "disagree"
        taus = ", ".join(f"{a} vs {b}: {t:.3f}" for (a, b), t in result.kendall_tau.items())
        lines.append(f"- **{traj}**: the solvers' first-run best schemes {agree}; Kendall tau "
                     f"{taus or 'n/a (one solver)'}.")
        for name, selection in result.selections.items():
            tied = z1000 in selection.score_of(z0).tied_with
            lines.append(f"  Under {name}, the paper's Z = 0 and Z = 1000 schemes "
                         f"{'tie' if tied else 'do not tie'} on this trajectory.")
        for study in result.seed_studies.values():
            lines.append(f"  {study.verdict}.")
            lines += [f"  - seed {run.seed}: best {best_labels(run)} "
                      f"(Q = {run.scores[0].q_index:.4e})" for run in study.runs]
        worst = min(result.path_checks, key=lambda c: c.worst_conditioning)
        lines.append(
            f"  Candidates singular on the path: {len(result.singular_candidates)}; worst "
            f"conditioning {worst.worst_conditioning:.3e} ({worst.scheme.label}, point "
            f"{worst.worst_index}).")
    return [*lines, "", "Q per candidate and solver: `<trajectory>_selection.csv` and "
            "`<trajectory>_q_per_scheme.png`; the best per seed: `<trajectory>_seeds_pso.csv`; "
            "best per trajectory: `table1.csv`.", ""]


def report_text(enumeration: SchemeEnumeration, selections: Mapping[str, SelectionResult],
                seeds: Sequence[int], workers: int, run_time_s: float,
                dynamics: Sequence[str] = (), added: Sequence[str] = ()) -> str:
    """The whole ``report.md``: summary, glossary, schemes, IK, Table 1, physics, model.

    ``dynamics`` holds the lines of the section "Dynamics", if any; ``added``
    those of a section another workflow adds after it.
    """
    first = next(iter(selections.values()))
    lines = [
        "# dualarm_opt: the paper's study reproduced", "",
        *_report_summary(enumeration, selections),
        "## Glossary", "", *[f"- {g}" for g in GLOSSARY],
        f"- **Tie**: two values tie when they are {tie_rule(first.tie_rtol)}, a relative "
        "tolerance; tied schemes share a rank and are joined by = in the tables.", "",
        *_report_schemes(enumeration),
        *_report_ik(selections),
        *_report_table1(selections),
        *beyond_section(selections),
        *dynamics,
        *added,
        "## Deviations from the paper", "",
        *[f"- {d}" for d in _deviations(bool(dynamics))],
        "", "## Run", "",
        *[f"- {name} settings: `{dict(sel.options)}`" for name, sel in first.selections.items()],
        f"- Seeds (stochastic solvers): {list(seeds)}; worker processes: {workers}",
        f"- Run time: {run_time_s:.1f} s. Solve times are wall-clock and vary between runs "
        "with the machine's other load, CPU frequency scaling and the worker processes sharing "
        "the cores; the results do not.",
        f"- Versions: {_versions()}", "",
    ]
    return "\n".join(lines)


def _deviations(with_dynamics: bool) -> list[str]:
    """The deviations; the mass model's (the last) says which sections of this report use it."""
    use = ("only the section *Dynamics* uses them, not Table 1, Q or the static loads of "
           "*Beyond the paper* (the payload alone)" if with_dynamics else
           "no result of this report uses them")
    return [*DEVIATIONS[:-1], f"{DEVIATIONS[-1]}; {use}."]
