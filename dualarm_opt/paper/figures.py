"""The paper study's figures: paths, joint motion, the robot, Q per candidate, trade-offs.

Each trajectory's figures are jobs (:class:`~dualarm_opt.figures.saving.FigureJob`)
that :func:`~dualarm_opt.paper.study.run_paper_study` draws over its worker
processes; the paper's Table 1 schemes are marked in them (:data:`PAPER_MARKS`).
"""

from __future__ import annotations

from functools import partial

from dualarm_opt.figures.saving import FigureJob
from dualarm_opt.figures.selection import plot_pareto, plot_scheme_indices
from dualarm_opt.figures.trajectory import plot_joint_motion, plot_planned_vs_solved, plot_robot
from dualarm_opt.mechanism import Mechanism
from dualarm_opt.outputs import ResultFolder
from dualarm_opt.paper.physics import PAPER_PAYLOAD, reference_criteria
from dualarm_opt.paper.published import PAPER_TABLE1
from dualarm_opt.paper.tables import best_labels
from dualarm_opt.physics.motion import joint_motion
from dualarm_opt.selection import SeedStudy, SelectionResult, SolverSelection

#: Captions of the paper's Table 1 schemes in the figures.
PAPER_MARKS = {f"paper {traj}": scheme for traj, scheme in PAPER_TABLE1.items()}


#: Pairs of criteria, one per panel of the Pareto figure.
PARETO_PANELS = (("q_paper", "peak_torque"), ("q_paper", "singularity_margin"),
                 ("peak_torque", "singularity_margin"))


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


def figure_jobs(folder: ResultFolder, mechanism: Mechanism, traj: str,
                result: SelectionResult) -> list[FigureJob]:
    """One trajectory's figures, to be drawn by :func:`~dualarm_opt.figures.saving.save_figures`."""
    iks = {name: s.ik for name, s in result.selections.items()}
    reference = result.reference
    jobs = [FigureJob(partial(plot_planned_vs_solved, mechanism, iks),
                      folder.path(f"{traj}_fig4_planned_vs_solved.png")),
            FigureJob(partial(plot_robot, mechanism, reference.ik),
                      folder.path(f"{traj}_robot.png"))]
    for name, selection in result.selections.items():
        profile = joint_motion(selection.ik.q, result.trajectory)
        study = result.seed_studies.get(name)
        chosen = result.best_of(name)[0]
        for arm in (1, 2):
            title = motion_title(arm, traj, selection, study)
            jobs.append(FigureJob(partial(plot_joint_motion, profile, mechanism, arm, title,
                                          chosen),
                                  folder.path(f"{traj}_motion_{name}_arm{arm}.png")))
    jobs.append(FigureJob(partial(plot_scheme_indices, result, PAPER_MARKS),
                          folder.path(f"{traj}_q_per_scheme.png")))
    criteria = reference_criteria(result)
    title = (f"Trajectory {traj}, {reference.solver}, {PAPER_PAYLOAD.mass_kg:g} kg at the "
             "platform centre (blue rings: the paper's schemes)")
    jobs.append(FigureJob(partial(plot_pareto, criteria, PARETO_PANELS, PAPER_MARKS, title),
                          folder.path(f"{traj}_pareto.png")))
    return jobs
