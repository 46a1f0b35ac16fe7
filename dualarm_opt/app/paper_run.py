"""The ``paper`` workflow: the study pipeline on the paper's spec, with the paper's own tables.

``dualarm-opt paper`` is ``dualarm-opt study`` on the paper's spec
(:func:`paper_spec`, the packaged ``study_paper.toml``;
:mod:`~dualarm_opt.app.mechanism_study`), with the paper's study added in
the same folder: Table 2, PSO against IPOPT on both arcs, Table 1, the
beyond-the-paper criteria and dynamics, and their figures
(:func:`~dualarm_opt.paper.study.run_paper_study`). The pipeline's files
(the robot drawn with its recommended motors and the paper's, the motion,
the margins and transmission, the JSON and CSV of every step,
``study.json``) sit beside the paper's, and its sections close the report.
The paper's solvers are :data:`PAPER_SOLVERS`; the seeds, the PSO's
settings and the workers are the caller's. Importing this module loads the
study's figures (matplotlib).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

from dualarm_opt.app.mechanism_study import (
    MechanismStudy,
    StudySpec,
    load_study_spec,
    run_mechanism_study,
)
from dualarm_opt.app.progress import Progress, no_progress
from dualarm_opt.app.select_run import run_count
from dualarm_opt.app.study_report import STUDY_FILES, report_text, study_data, study_pictures
from dualarm_opt.paper.study import AddedOutputs, PaperStudy, paper_text, run_paper_study
from dualarm_opt.paper.trajectories import PAPER_POINTS, PAPER_TRAJECTORIES

#: The solvers the paper compares: its PSO against IPOPT.
PAPER_SOLVERS = ("pso", "ipopt")


def paper_spec() -> StudySpec:
    """The paper's study spec: the packaged ``study_paper.toml`` (``dualarm-opt examples``)."""
    with resources.as_file(resources.files("dualarm_opt") / "data" / "study_paper.toml") as path:
        return load_study_spec(path)


#: The files the pipeline adds to the paper's folder (its report joins the paper's).
PIPELINE_FILES = tuple(name for name in STUDY_FILES if name != "report.md")


@dataclass(frozen=True)
class PaperRun:
    """What ``dualarm-opt paper`` computed and wrote.

    Attributes
    ----------
    paper
        The paper's study: its tables, figures and files.
    pipeline
        The study pipeline on the paper's spec.
    """

    paper: PaperStudy
    pipeline: MechanismStudy


def pipeline_outputs(study: MechanismStudy) -> AddedOutputs:
    """The study pipeline's files, its pictures to draw and its report section."""
    spec = study.spec
    files = study_data(study)
    files.pop("report.md")
    pictures = study_pictures(study)
    intro = ("The same robot through `dualarm-opt study` (the spec `study_paper.toml` of "
             "`dualarm-opt examples`), as any robot goes: as a tree with one loop closure, the "
             f"path `{spec.trajectory}` by the closed-loop `{spec.solvers[0]}` solver, the "
             f"{spec.candidates} "
             "best schemes by score ranked by Q with their dynamic loads, margins and "
             "transmission. The designers' motors here are the paper's choice for "
             f"{spec.trajectory} (Table 1). Its files: {', '.join(sorted([*files, *pictures]))}.")
    section = report_text(study, "The study pipeline on the paper's robot", level=2)
    head, rest = section.split("\n", 1)
    return AddedOutputs(files, [head, "", intro, rest, ""], pictures)


def run_paper(out: str | Path, seeds: Sequence[int] = (0, 1, 2),
              solver_options: Mapping[str, Mapping[str, Any]] | None = None,
              workers: int = 1, progress: Progress = no_progress) -> PaperRun:
    """Run the paper's study and the pipeline on its spec into the folder ``out``.

    One ``progress`` step per solved point of every trajectory, solver and
    seed, then the pipeline's stages (:func:`.run_mechanism_study`); its
    pictures are drawn with the paper's figures, over the workers.
    """
    spec = paper_spec()
    done: list[MechanismStudy] = []

    def add() -> AddedOutputs:
        done.append(run_mechanism_study(spec, progress))
        return pipeline_outputs(done[0])

    total = len(PAPER_TRAJECTORIES) * run_count(PAPER_SOLVERS, len(seeds)) * PAPER_POINTS
    with progress(total, "paper study") as step:
        paper = run_paper_study(out, solvers=PAPER_SOLVERS, seeds=seeds,
                                solver_options=solver_options, workers=workers, progress=step,
                                added_names=PIPELINE_FILES, add=add)
    return PaperRun(paper, done[0])


def paper_run_text(run: PaperRun) -> list[str]:
    """The paper study's lines (:func:`~dualarm_opt.paper.study.paper_text`), the pipeline's."""
    best = run.pipeline.best
    ipopt = run.paper.selections[run.pipeline.spec.trajectory].best_of("ipopt")
    agrees = any(s.joints == tuple(j + 1 for j in best.joints) for s in ipopt)
    lines = paper_text(run.paper)
    lines.insert(-1, f"study pipeline on {run.pipeline.spec.trajectory}: recommends joints "
                 f"{' '.join(str(j + 1) for j in best.joints)} "
                 f"({'the same as' if agrees else 'not'} IPOPT's best)")
    return lines
