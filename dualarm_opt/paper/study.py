"""The paper's whole study as one job: ``dualarm-opt paper``.

Enumerates the schemes (Table 2), solves both paper trajectories with each
solver, ranks the candidates (Table 1) and writes tables
(:mod:`~dualarm_opt.paper.tables`), figures (:mod:`~dualarm_opt.paper.figures`)
and a report that sets the paper's published numbers beside the measured
ones (:mod:`dualarm_opt.paper.report`); :func:`paper_text` sums it up on the
command line. Every argument and the output folder are checked before
anything is solved; the folder is written all at once
(:class:`~dualarm_opt.outputs.ResultFolder`). Every file except the timing
and version lines of the report depends only on the settings and seeds, not
on the number of worker processes.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from dualarm_opt.exceptions import InvalidParameterError
from dualarm_opt.figures.saving import FigureJob, save_figures
from dualarm_opt.mechanism import Mechanism
from dualarm_opt.outputs import ResultFolder, csv_text
from dualarm_opt.paper.figures import figure_jobs
from dualarm_opt.paper.physics import BEYOND_CRITERIA, PAPER_PAYLOAD, scheme_forces
from dualarm_opt.paper.published import (
    PAPER_BALANCED_COUNT,
    PAPER_CANDIDATE_COUNT,
    PAPER_RANK6_COUNT,
)
from dualarm_opt.paper.report.document import report_text
from dualarm_opt.paper.report.dynamics import dynamics_section
from dualarm_opt.paper.robot import PAPER_DEFAULTS, paper_mechanism
from dualarm_opt.paper.tables import (
    error_rows,
    joint_rows,
    physics_rows,
    scheme_rows,
    seed_rows,
    selection_rows,
    table1_rows,
)
from dualarm_opt.paper.trajectories import PAPER_TRAJECTORIES, paper_trajectory
from dualarm_opt.schemes import SchemeEnumeration, enumerate_schemes
from dualarm_opt.selection import SelectionOptions, SelectionResult, select_schemes
from dualarm_opt.solvers import is_stochastic

if TYPE_CHECKING:
    from matplotlib.figure import Figure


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


@dataclass(frozen=True)
class AddedOutputs:
    """What another workflow adds to the paper's folder once the study is solved.

    Attributes
    ----------
    files
        File contents by name, each name one of the ``added_names`` given to
        :func:`run_paper_study`.
    section
        The lines of the report's section that presents them.
    pictures
        Pictures to draw by name (a figure, or a file's bytes), each one of
        the ``added_names``: drawn with the study's figures, over its workers.
    """

    files: Mapping[str, str]
    section: Sequence[str]
    pictures: Mapping[str, Callable[[], Figure | bytes]] = field(default_factory=dict)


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
         .write_text(csv_text(joint_rows(selection.ik.q))))
        folder.path(f"{traj}_errors_{name}.csv").write_text(csv_text(error_rows(selection.ik)))
        study = result.seed_studies.get(name)
        if study is not None:
            folder.path(f"{traj}_seeds_{name}.csv").write_text(csv_text(seed_rows(study.runs)))
    folder.path(f"{traj}_selection.csv").write_text(csv_text(selection_rows(result)))
    folder.path(f"{traj}_physics.csv").write_text(csv_text(physics_rows(result)))


def run_paper_study(
    out_dir: str | Path = "paper-results",
    *,
    solvers: Sequence[str] = ("pso", "ipopt"),
    seeds: Sequence[int] = (0, 1, 2),
    solver_options: Mapping[str, Mapping[str, Any]] | None = None,
    mechanism: Mechanism | None = None,
    workers: int = 1,
    progress: Callable[[int], None] | None = None,
    added_names: Sequence[str] = (),
    add: Callable[[], AddedOutputs] | None = None,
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
    added_names, add
        The names of the files another workflow adds (checked with the
        study's before any solve), and the call that makes them and their
        report section once the study is solved (the ``paper`` command's
        mechanism study, :mod:`dualarm_opt.app.paper_run`).

    Raises
    ------
    ~dualarm_opt.exceptions.OutputPathError
        Before any solve, when the output folder cannot be written.
    """
    start = time.perf_counter()
    options = SelectionOptions(solvers=solvers, seeds=seeds, solver_options=solver_options,
                               workers=workers, progress=progress, criteria=BEYOND_CRITERIA,
                               payload=PAPER_PAYLOAD, study_defaults=PAPER_DEFAULTS)
    mechanism = _paper_robot(mechanism)
    solvers, seeds, workers = tuple(options.solvers), tuple(options.seeds), options.workers
    names = paper_file_names(solvers)
    clash = sorted(set(names) & set(added_names))
    if clash:
        raise InvalidParameterError(f"added_names: {clash[0]} is one of the study's own files")
    folder = ResultFolder(out_dir, (*names, *added_names))
    enumeration = enumerate_schemes(
        mechanism, mechanism.configuration(PAPER_DEFAULTS.reference_configuration),
        per_limb=PAPER_DEFAULTS.per_limb, min_score=PAPER_DEFAULTS.min_score)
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
        added = add() if add is not None else AddedOutputs({}, ())
        unknown = sorted((set(added.files) | set(added.pictures)) - set(added_names))
        if unknown:
            raise InvalidParameterError(f"add: {unknown[0]} is not one of the added_names")
        for name, content in added.files.items():
            folder.path(name).write_text(content)
        pictures = [FigureJob(draw, folder.path(name)) for name, draw in added.pictures.items()]
        save_figures([*pictures, *(job for traj, result in selections.items()
                                   for job in figure_jobs(folder, mechanism, traj, result))],
                     workers)
        folder.path("table1.csv").write_text(csv_text(table1_rows(selections)))
        dynamics = dynamics_section(selections, scheme_forces(mechanism, selections))
        run_time = time.perf_counter() - start
        folder.path("report.md").write_text(report_text(
            enumeration, selections, seeds, workers, run_time, dynamics, added.section))
    files = tuple(folder.final_path(name) for name in (*names, *added.files, *added.pictures))
    return PaperStudy(folder.out, enumeration, selections, files, run_time)


def paper_text(study: PaperStudy) -> list[str]:
    """The counts beside the paper's, each solver's best scheme per trajectory, the files."""
    enumeration = study.enumeration
    lines = [f"rank-6 passive sets {enumeration.valid_count} (paper {PAPER_RANK6_COUNT}), "
             f"balanced {len(enumeration.balanced)} (paper {PAPER_BALANCED_COUNT}), "
             f"candidates {len(enumeration.candidates)} (paper {PAPER_CANDIDATE_COUNT})"]
    for traj, result in study.selections.items():
        for name in result.selections:
            how = " (mean over seeds)" if name in result.seed_studies else ""
            lines.append(f"{traj} {name:>5}: best "
                         f"{' = '.join(s.label for s in result.best_of(name))}{how}")
    lines.append(f"{len(study.files)} files written to {study.out_dir} in "
                 f"{study.run_time_s:.1f} s; see {study.out_dir / 'report.md'}")
    return lines
