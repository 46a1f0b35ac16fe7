"""The ``paper`` workflow: the paper's whole study, PSO against IPOPT, into one folder.

The study's solvers are the paper's (:data:`PAPER_SOLVERS`); the seeds, the
PSO's settings and the workers are the caller's. Importing this module loads
the study's figures (matplotlib).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from dualarm_opt.app.progress import Progress, no_progress
from dualarm_opt.app.select_run import run_count
from dualarm_opt.paper.study import PaperStudy, run_paper_study
from dualarm_opt.paper.trajectories import PAPER_POINTS, PAPER_TRAJECTORIES

#: The solvers the paper compares: its PSO against IPOPT.
PAPER_SOLVERS = ("pso", "ipopt")


def run_paper(out: str | Path, seeds: Sequence[int] = (0, 1, 2),
              solver_options: Mapping[str, Mapping[str, Any]] | None = None,
              workers: int = 1, progress: Progress = no_progress) -> PaperStudy:
    """Run the paper's study into the folder ``out`` (:func:`.run_paper_study`).

    One ``progress`` step per solved point of every trajectory, solver and seed.
    """
    total = len(PAPER_TRAJECTORIES) * run_count(PAPER_SOLVERS, len(seeds)) * PAPER_POINTS
    with progress(total, "paper study") as step:
        return run_paper_study(out, solvers=PAPER_SOLVERS, seeds=seeds,
                               solver_options=solver_options, workers=workers, progress=step)
