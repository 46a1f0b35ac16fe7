"""The paper's whole study as one job: ``dualarm-opt paper``.

Enumerates the schemes (Table 2), solves both paper trajectories with each
solver, ranks the candidates (Table 1) and writes tables, figures and a
report that sets the paper's published numbers beside the measured ones.
Every argument and the output folder are checked before anything is solved;
the folder is written all at once (:class:`~dualarm_opt.outputs.ResultFolder`).
Every file except the timing and version lines of the report depends only on
the settings and seeds, not on the number of worker processes.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Any

from dualarm_opt.exceptions import InvalidParameterError
from dualarm_opt.figures.saving import FigureJob, save_figures
from dualarm_opt.figures.selection import plot_pareto, plot_scheme_indices
from dualarm_opt.figures.trajectory import plot_joint_motion, plot_planned_vs_solved, plot_robot
from dualarm_opt.mechanism import Mechanism
from dualarm_opt.outputs import ResultFolder, csv_text
from dualarm_opt.paper.dynamics import report_lines as dynamics_lines
from dualarm_opt.paper.dynamics import scheme_forces
from dualarm_opt.paper.physics import (
    BEYOND_CRITERIA,
    PAPER_PAYLOAD,
    PARETO_PANELS,
    physics_criteria,
    physics_rows,
)
from dualarm_opt.paper.published import (
    PAPER_TABLE1,
)
from dualarm_opt.paper.report import report_text
from dualarm_opt.paper.robot import paper_mechanism
from dualarm_opt.paper.tables import error_rows, joint_rows, scheme_rows, seed_rows, table1_rows
from dualarm_opt.paper.trajectories import PAPER_TRAJECTORIES, paper_trajectory
from dualarm_opt.physics.motion import joint_motion
from dualarm_opt.schemes import SchemeEnumeration, enumerate_schemes
from dualarm_opt.selection import (
    SeedStudy,
    SelectionOptions,
    SelectionResult,
    SolverSelection,
    best_labels,
    q_table,
    select_schemes,
)
from dualarm_opt.solvers import (
    is_stochastic,
)

#: Captions of the paper's Table 1 schemes in the figures.
PAPER_MARKS = {f"paper {traj}": scheme for traj, scheme in PAPER_TABLE1.items()}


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


def paper_file_names(solvers: Sequence[str]) -> tuple[str, ...]:
    """Every file :func:`run_paper_study` writes for ``solvers``."""
    names = ["table2.csv", "candidates.csv", "table1.csv", "report.md"]
    for traj in PAPER_TRAJECTORIES:
        names += [f"{traj}_fig4_planned_vs_solved.png", f"{traj}_selection.csv",
                  f"{traj}_q_per_scheme.png", f"{traj}_robot.png", f"{traj}_physics.csv",
                  f"{traj}_pareto.png"]
        for name in solvers:
            names += [f"{traj}_joints_{name}.csv", f"{traj}_errors_{name}.csv",
                      *(f"{traj}_motion_{name}_arm{arm}.png" for arm in (1, 2))]
            if is_stochastic(name):
                names.append(f"{traj}_seeds_{name}.csv")
    return tuple(names)


def _paper_robot(mechanism: Mechanism | None) -> Mechanism:
    """The paper's robot: the one given, or the default."""
    if mechanism is not None and (not isinstance(mechanism, Mechanism)
                                  or "paper-initial" not in mechanism.configurations):
        raise InvalidParameterError(
            "mechanism must be the paper's robot, paper_mechanism(parameters), got "
            f"{getattr(mechanism, 'name', type(mechanism).__name__)!r}")
    return mechanism or paper_mechanism()


def _write_tables(folder: ResultFolder, traj: str, result: SelectionResult) -> None:
    """Write one trajectory's CSV files."""
    for name, selection in result.selections.items():
        (folder.path(f"{traj}_joints_{name}.csv")
         .write_text(csv_text(joint_rows(selection.ik.q_rad))))
        folder.path(f"{traj}_errors_{name}.csv").write_text(csv_text(error_rows(selection.ik)))
        study = result.seed_studies.get(name)
        if study is not None:
            folder.path(f"{traj}_seeds_{name}.csv").write_text(csv_text(seed_rows(study.runs)))
    folder.path(f"{traj}_selection.csv").write_text(csv_text(q_table(result)))
    folder.path(f"{traj}_physics.csv").write_text(csv_text(physics_rows(result)))


def motion_title(arm: int, traj: str, selection: SolverSelection,
                 study: SeedStudy | None = None) -> str:
    """Title of a joint-motion figure: whose curves, and which ranking chose the bold scheme.

    Parameters
    ----------
    arm
        1-based arm (limb) number.
    traj
        Trajectory name.
    selection
        The run whose joint curves the figure draws (for a stochastic solver
        its first seed).
    study
        For a stochastic solver, the runs over every seed: the bold scheme is
        then the best by Q averaged over the seeds, which need not be the
        drawn seed's own best (the title names both).

    Returns
    -------
    str
        The arm, trajectory, solver (and seed); on the next line the bold
        scheme and the ranking that chose it, with ties counted; for a
        stochastic solver a third line with the drawn seed's own best.
    """
    if study is None:
        best, ranking = selection.best, "by Q of this run"
        head = f"Arm {arm}, trajectory {traj}, solver {selection.solver}"
        own = ""
    else:
        best = study.mean_best
        seeds = ", ".join(str(run.seed) for run in study.runs)
        ranking = f"by Q averaged over the {len(study.runs)} seeds ({seeds})"
        head = (f"Arm {arm}, trajectory {traj}, solver {selection.solver}: the joint curves "
                f"of seed {selection.seed}")
        own = f"\n(seed {selection.seed}'s own best: {best_labels(selection)})"
    tied = f" (the first of {len(best)} tied)" if len(best) > 1 else ""
    return f"{head}\nbold: {best[0].label}, the best scheme {ranking}{tied}{own}"


def _figures(folder: ResultFolder, mechanism: Mechanism, traj: str,
             result: SelectionResult) -> list[FigureJob]:
    """One trajectory's figures, to be drawn by :func:`save_figures`."""
    iks = {name: s.ik for name, s in result.selections.items()}
    reference = result.reference
    jobs = [FigureJob(partial(plot_planned_vs_solved, mechanism, iks),
                      folder.path(f"{traj}_fig4_planned_vs_solved.png")),
            FigureJob(partial(plot_robot, mechanism, reference.ik),
                      folder.path(f"{traj}_robot.png"))]
    for name, selection in result.selections.items():
        profile = joint_motion(selection.ik.q_rad, result.trajectory)
        study = result.seed_studies.get(name)
        chosen = result.best_of(name)[0]
        for arm in (1, 2):
            title = motion_title(arm, traj, selection, study)
            jobs.append(FigureJob(partial(plot_joint_motion, profile, mechanism, arm, title,
                                          chosen),
                                  folder.path(f"{traj}_motion_{name}_arm{arm}.png")))
    jobs.append(FigureJob(partial(plot_scheme_indices, result, PAPER_MARKS),
                          folder.path(f"{traj}_q_per_scheme.png")))
    solver, criteria = physics_criteria(result)
    title = (f"Trajectory {traj}, {solver}, {PAPER_PAYLOAD.mass_kg:g} kg at the platform "
             "centre (blue rings: the paper's schemes)")
    jobs.append(FigureJob(partial(plot_pareto, criteria, PARETO_PANELS, PAPER_MARKS, title),
                          folder.path(f"{traj}_pareto.png")))
    return jobs


def run_paper_study(
    out_dir: str | Path = "paper-results",
    *,
    solvers: Sequence[str] = ("pso", "ipopt"),
    seeds: Sequence[int] = (0, 1, 2),
    solver_options: Mapping[str, Mapping[str, Any]] | None = None,
    mechanism: Mechanism | None = None,
    workers: int = 1,
    progress: Callable[[int], None] | None = None,
) -> PaperStudy:
    """Run the paper's study and write its tables, figures and report.

    Parameters
    ----------
    out_dir
        Output folder. It is replaced as a whole when the study ends; it
        may not exist yet, or hold an earlier study (see
        :class:`~dualarm_opt.outputs.ResultFolder`).
    solvers
        Registered solvers to compare (default pso and ipopt).
    seeds
        Seeds of the stochastic solvers: distinct non-negative integers.
    solver_options
        Per solver, constructor options (for example reduced PSO settings).
    mechanism
        The paper's robot (default ``dualarm_opt.paper.robot_mechanism``
        with the parameters of ``docs/model.md``; pass ``paper_mechanism(p)``
        for other :class:`~dualarm_opt.paper.robot.RobotParameters`).
    workers
        Processes for the trajectory solves (see :func:`.select_scheme`) and
        then for drawing the figures.
    progress
        Called once per solved trajectory point.

    Raises
    ------
    ~dualarm_opt.exceptions.OutputPathError
        Before any solve, when the output folder cannot be written.
    """
    start = time.perf_counter()
    options = SelectionOptions(solvers=solvers, seeds=seeds, solver_options=solver_options,
                               workers=workers, progress=progress, criteria=BEYOND_CRITERIA,
                               payload=PAPER_PAYLOAD)
    mechanism = _paper_robot(mechanism)
    solvers, seeds, workers = tuple(options.solvers), tuple(options.seeds), options.workers
    folder = ResultFolder(out_dir, paper_file_names(solvers))
    enumeration = enumerate_schemes(mechanism,
                                    mechanism.configuration(mechanism.reference_configuration))
    selections = select_schemes(
        mechanism, [paper_trajectory(traj) for traj in PAPER_TRAJECTORIES], options,
        candidates=enumeration.candidates)
    with folder:
        folder.path("table2.csv").write_text(
            csv_text(scheme_rows(enumeration, enumeration.balanced)))
        folder.path("candidates.csv").write_text(
            csv_text(scheme_rows(enumeration, enumeration.candidates)))
        for traj, result in selections.items():
            _write_tables(folder, traj, result)
        save_figures([job for traj, result in selections.items()
                      for job in _figures(folder, mechanism, traj, result)], workers)
        folder.path("table1.csv").write_text(csv_text(table1_rows(selections)))
        dynamics = dynamics_lines(selections, scheme_forces(mechanism, selections))
        run_time = time.perf_counter() - start
        folder.path("report.md").write_text(
            report_text(enumeration, selections, seeds, workers, run_time, dynamics))
    files = tuple(folder.final_path(name) for name in paper_file_names(solvers))
    return PaperStudy(folder.out, enumeration, selections, files, run_time)
