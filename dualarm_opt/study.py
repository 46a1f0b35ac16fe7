"""The paper's whole study as one job: ``dualarm-opt paper``.

Enumerates the schemes (Table 2), solves both paper trajectories with each
solver, ranks the candidates (Table 1) and writes tables, figures and a
report that sets the paper's published numbers beside the measured ones.
Every file except the timing and version lines of the report depends only on
the settings and seeds, not on the number of worker processes.
"""

from __future__ import annotations

import csv
import platform
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np

from dualarm_opt.exceptions import InputFileError
from dualarm_opt.metrics import joint_motion
from dualarm_opt.model import DualArmRobot
from dualarm_opt.plotting import plot_joint_motion, plot_planned_vs_solved, plot_scheme_indices
from dualarm_opt.screws import InputScheme, SchemeEnumeration, enumerate_schemes
from dualarm_opt.selection import (
    SelectionResult,
    best_labels,
    q_table,
    select_scheme,
)
from dualarm_opt.trajectory import PAPER_TRAJECTORIES, paper_trajectory

#: Numbers the paper publishes.
PAPER_RANK6_COUNT = 158
PAPER_BALANCED_COUNT = 58
PAPER_CANDIDATE_COUNT = 26
PAPER_ERROR_CLAIM_MM = 1e-11
PAPER_TABLE1: dict[str, InputScheme] = {
    "z0": InputScheme((2, 3, 4, 7, 8, 9, 10, 13), 46),
    "z1000": InputScheme((2, 3, 4, 6, 8, 9, 10, 14), 46),
}
#: Deviations of the model from the paper (``model.md``).
DEVIATIONS = (
    "Frames: Z is vertical everywhere; the paper's eq. (6) uses y as vertical.",
    "Eq. (8) typos fixed: `c1 s2` in n_x read as `c1 s5`, the sign inside a_y, o_z printed "
    "twice; the orientation is R = Rz(t1 + t5) Ry(-t6) Rz(t7).",
    "Missing parameters chosen: l1 = 1200 mm, m = 200 mm (the paper gives only l2 = 200 mm, "
    "l3 = 250 mm).",
    "Grasp rotation R_G = Rz(20 deg) Ry(-90 deg) instead of the paper's R_G = I, which would "
    "put the wrist on its singularity (t6 = 0).",
    "Initial configuration for the screw analysis: all parallelogram sides parallel "
    "(t2 = t3 = t4), wrist axes along Z, X, Y. There one limb alone spans only 5 dimensions "
    "(its three parallelogram twists coincide), unlike the paper's claim after eq. (4).",
    "Rank test on twists whose linear parts are divided by 3 l1 + m, with a relative "
    "tolerance on the smallest singular value.",
    "PSO: one particle starts at the previous solution and the rest around it; termination "
    "by an iteration cap and a relative stall tolerance (the paper's f < 1e-5 is never met "
    "by eq. (12) with alpha = 1e3).",
)


@dataclass(frozen=True)
class PaperStudy:
    """What :func:`run_paper_study` computed and wrote.

    Attributes
    ----------
    out_dir
        Output folder.
    enumeration
        Scheme enumeration at the paper's initial configuration.
    selections
        Per trajectory name, the selection under every solver.
    files
        Every file written.
    run_time_s
        Wall-clock time of the study [s].
    """

    out_dir: Path
    enumeration: SchemeEnumeration
    selections: Mapping[str, SelectionResult]
    files: tuple[Path, ...]
    run_time_s: float


def _write_csv(path: Path, rows: Iterable[Mapping[str, Any]]) -> Path:
    rows = list(rows)
    with path.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        for row in rows:
            writer.writerow({k: (f"{v:.17g}" if isinstance(v, float) else v)
                             for k, v in row.items()})
    return path


def _scheme_rows(enumeration: SchemeEnumeration,
                 schemes: Sequence[InputScheme]) -> list[dict[str, Any]]:
    return [{"number": k + 1, "joints": " ".join(map(str, s.joints)), "labels": s.label,
             "score": s.score, "conditioning": enumeration.conditioning[s]}
            for k, s in enumerate(schemes)]


def _joint_rows(q_rad: np.ndarray) -> list[dict[str, Any]]:
    return [{"point": i, **{f"q{j + 1}_rad": float(v) for j, v in enumerate(row)}}
            for i, row in enumerate(q_rad)]


def _error_rows(selection: SelectionResult, solver: str) -> list[dict[str, Any]]:
    ik = selection.selections[solver].ik
    return [{"point": i,
             "position_error_arm1_mm": float(ik.position_error_mm[i, 0]),
             "position_error_arm2_mm": float(ik.position_error_mm[i, 1]),
             "orientation_error_arm1_rad": float(ik.orientation_error_rad[i, 0]),
             "orientation_error_arm2_rad": float(ik.orientation_error_rad[i, 1]),
             "success": bool(ik.success[i].all())}
            for i in range(ik.trajectory.n_points)]


def _table1_rows(selections: Mapping[str, SelectionResult]) -> list[dict[str, Any]]:
    rows = []
    for traj, result in selections.items():
        paper = PAPER_TABLE1.get(traj)
        for name, selection in result.selections.items():
            best = selection.scores[0]
            row: dict[str, Any] = {
                "trajectory": traj, "solver": name, "best": best_labels(selection),
                "best_joints": " | ".join(" ".join(map(str, s.joints)) for s in selection.best),
                "tied_at_best": len(selection.best), "Q_rad2_s4": best.q_index,
            }
            if paper is not None:
                row["paper_best"] = paper.label
                row["paper_best_rank"] = selection.score_of(paper).rank
            if name in result.seed_studies:
                row["seed_verdict"] = result.seed_studies[name].verdict
            rows.append(row)
    return rows


def _save(fig: Any, path: Path) -> Path:
    fig.savefig(path, dpi=110)
    return path


def _versions() -> str:
    names = ("dualarm_opt", "numpy", "scipy", "casadi", "pyswarms", "cvxpy", "matplotlib")
    found = []
    for name in names:
        try:
            found.append(f"{name} {metadata.version(name)}")
        except metadata.PackageNotFoundError:
            found.append(f"{name} (not installed)")
    return f"Python {platform.python_version()}; " + ", ".join(found)


def _report_schemes(enumeration: SchemeEnumeration) -> list[str]:
    return [
        "## Input schemes (screw theory, section 2.1)", "",
        "| quantity | paper | this run |", "|---|---|---|",
        f"| rank-6 passive sets of 3003 | {PAPER_RANK6_COUNT} | {enumeration.rank6_count} |",
        f"| balanced schemes (4 per arm) | {PAPER_BALANCED_COUNT} | {len(enumeration.balanced)} |",
        f"| candidates (score >= 44) | {PAPER_CANDIDATE_COUNT} | {len(enumeration.candidates)} |",
        "", "### Table 2: balanced schemes (candidates marked *)", "",
        "| # | actuated joints | labels | score | conditioning |", "|---|---|---|---|---|",
        *[f"| {k + 1}{'*' if s in enumeration.candidates else ''} | "
          f"{' '.join(map(str, s.joints))} | {s.label} | {s.score} | "
          f"{enumeration.conditioning[s]:.3e} |" for k, s in enumerate(enumeration.balanced)],
        "", "The same in `table2.csv`; the candidates alone in `candidates.csv`.", "",
    ]


def _report_ik(selections: Mapping[str, SelectionResult]) -> list[str]:
    lines = [
        "## Inverse kinematics (section 2.2)", "",
        f"The paper reports errors of order {PAPER_ERROR_CLAIM_MM:g} mm for its PSO.", "",
        "| trajectory | solver | max position error [mm] | median [mm] "
        "| max orientation error [rad] | total solve time [s] |",
        "|---|---|---|---|---|---|",
    ]
    for traj, result in selections.items():
        for name, selection in result.selections.items():
            ik = selection.ik
            lines.append(
                f"| {traj} | {name} | {ik.position_error_mm.max():.3e} | "
                f"{np.median(ik.position_error_mm):.3e} | {ik.orientation_error_rad.max():.3e} | "
                f"{ik.solve_time_s.sum():.3f} |")
    return [*lines, "", "Joint angles: `<trajectory>_joints_<solver>.csv`; pose errors: "
            "`<trajectory>_errors_<solver>.csv`; planned vs solved: "
            "`<trajectory>_fig4_planned_vs_solved.png`; joint curves (Figs. 6-9): "
            "`<trajectory>_motion_<solver>_arm<n>.png`.", ""]


def _report_table1(selections: Mapping[str, SelectionResult], seeds: Sequence[int]) -> list[str]:
    lines = ["## Best schemes (Table 1, section 3)", "",
             "| trajectory | solver | best (ties joined by =) | Q [rad²/s⁴] | paper's best "
             "| its rank here |", "|---|---|---|---|---|---|"]
    for traj, result in selections.items():
        paper = PAPER_TABLE1[traj]
        for name, selection in result.selections.items():
            lines.append(f"| {traj} | {name} | {best_labels(selection)} | "
                         f"{selection.scores[0].q_index:.4e} | {paper.label} | "
                         f"{selection.score_of(paper).rank} |")
    lines.append("")
    z0, z1000 = PAPER_TABLE1["z0"], PAPER_TABLE1["z1000"]
    for traj, result in selections.items():
        agree = "agree" if result.best_agree else "disagree"
        taus = ", ".join(f"{a} vs {b}: {t:.3f}" for (a, b), t in result.kendall_tau.items())
        lines.append(f"- **{traj}**: the solvers' best schemes {agree}; Kendall tau {taus}.")
        for name, selection in result.selections.items():
            tied = z1000 in selection.score_of(z0).tied_with
            lines.append(f"  Under {name}, the paper's Z = 0 and Z = 1000 schemes "
                         f"{'tie' if tied else 'do not tie'} on this trajectory.")
        for study in result.seed_studies.values():
            lines.append(f"  {study.verdict} (seeds {', '.join(map(str, seeds))}).")
        worst = min(result.path_checks, key=lambda c: c.worst_conditioning)
        lines.append(
            f"  Candidates singular on the path: {len(result.singular_candidates)}; worst "
            f"conditioning {worst.worst_conditioning:.3e} ({worst.scheme.label}, point "
            f"{worst.worst_index}).")
    return [*lines, "", "Q per candidate and solver: `<trajectory>_selection.csv` and "
            "`<trajectory>_q_per_scheme.png`; best per trajectory: `table1.csv`.", ""]


def _report(enumeration: SchemeEnumeration, selections: Mapping[str, SelectionResult],
            seeds: Sequence[int], run_time_s: float) -> str:
    first = next(iter(selections.values()))
    lines = [
        "# dualarm_opt: the paper's study reproduced", "",
        *_report_schemes(enumeration),
        *_report_ik(selections),
        *_report_table1(selections, seeds),
        "## Deviations from the paper", "",
        *[f"- {d}" for d in DEVIATIONS],
        "", "## Run", "",
        *[f"- {name} settings: `{dict(sel.options)}`" for name, sel in first.selections.items()],
        f"- Seeds (pso): {list(seeds)}", f"- Run time: {run_time_s:.1f} s",
        f"- Versions: {_versions()}", "",
    ]
    return "\n".join(lines)


def run_paper_study(
    out_dir: str | Path = "paper-results",
    *,
    solvers: Sequence[str] = ("pso", "ipopt"),
    seeds: Sequence[int] = (0, 1, 2),
    solver_options: Mapping[str, Mapping[str, Any]] | None = None,
    robot: DualArmRobot | None = None,
    workers: int = 1,
    progress: Callable[[int], None] | None = None,
) -> PaperStudy:
    """Run the paper's study and write its tables, figures and report.

    Parameters
    ----------
    out_dir
        Output folder, created if needed.
    solvers
        Solvers to compare (default pso and ipopt).
    seeds
        Seeds of the stochastic solvers.
    solver_options
        Per solver, constructor options (for example reduced PSO settings).
    robot
        The robot model (default :class:`DualArmRobot`).
    workers
        Processes for the trajectory solves (see :func:`select_scheme`).
    progress
        Called once per solved trajectory point.
    """
    start = time.perf_counter()
    out = Path(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputFileError(f"cannot create output folder {out}: {exc}") from exc
    robot = robot or DualArmRobot()
    enumeration = enumerate_schemes(robot, robot.initial_configuration())
    files = [
        _write_csv(out / "table2.csv", _scheme_rows(enumeration, enumeration.balanced)),
        _write_csv(out / "candidates.csv", _scheme_rows(enumeration, enumeration.candidates)),
    ]
    selections: dict[str, SelectionResult] = {}
    for traj in PAPER_TRAJECTORIES:
        trajectory = paper_trajectory(traj)
        result = select_scheme(robot, trajectory, solvers, enumeration.candidates, seeds=seeds,
                               solver_options=solver_options, workers=workers,
                               progress=progress)
        selections[traj] = result
        iks = {name: s.ik for name, s in result.selections.items()}
        files.append(_save(plot_planned_vs_solved(robot, iks),
                           out / f"{traj}_fig4_planned_vs_solved.png"))
        for name, selection in result.selections.items():
            files.append(_write_csv(out / f"{traj}_joints_{name}.csv",
                                    _joint_rows(selection.ik.q_rad)))
            files.append(_write_csv(out / f"{traj}_errors_{name}.csv", _error_rows(result, name)))
            profile = joint_motion(selection.ik.q_rad, trajectory)
            for arm in (1, 2):
                title = f"Arm {arm}, trajectory {traj}, solver {name}"
                files.append(_save(plot_joint_motion(profile, arm, title),
                                   out / f"{traj}_motion_{name}_arm{arm}.png"))
        files.append(_write_csv(out / f"{traj}_selection.csv", q_table(result)))
        files.append(_save(plot_scheme_indices(result), out / f"{traj}_q_per_scheme.png"))
        for name, study in result.seed_studies.items():
            files.append(_write_csv(out / f"{traj}_seeds_{name}.csv", [
                {"seed": run.seed, "best": best_labels(run), "Q_rad2_s4": run.scores[0].q_index}
                for run in study.runs]))
    files.append(_write_csv(out / "table1.csv", _table1_rows(selections)))
    run_time = time.perf_counter() - start
    report = out / "report.md"
    report.write_text(_report(enumeration, selections, seeds, run_time))
    files.append(report)
    return PaperStudy(out, enumeration, selections, tuple(files), run_time)
