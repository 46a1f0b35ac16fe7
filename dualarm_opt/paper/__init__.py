"""The paper's dual-arm robot, one built-in among others, and the study that reproduces it.

*Research on Input Scheme Selection of a Novel Parallel Mechanism*: two
7-joint arms holding one object. This package is a plugin of the library, as
a third-party package would be: ``dualarm_opt``'s entry points name its robot
as the built-in mechanism ``paper`` (:data:`PAPER_PLUGIN`: its lengths as
parameters, the counts the paper publishes), its trajectories ``z0`` and
``z1000`` (:func:`paper_z0`, :func:`paper_z1000`), and its closed-form IK
solver ``analytic`` (:data:`ANALYTIC_PLUGIN`), offered for this mechanism
only. Importing it registers nothing (see :mod:`dualarm_opt.plugins`).

- :mod:`~dualarm_opt.paper.robot`: the robot as a mechanism described by data;
- :mod:`~dualarm_opt.paper.trajectories`: its two arcs;
- :mod:`~dualarm_opt.paper.analytic`: its closed-form IK solver, and
  :mod:`~dualarm_opt.paper.closed_form` the closed form it runs;
- :mod:`~dualarm_opt.paper.published`: what the paper publishes, and where the model departs;
- :mod:`~dualarm_opt.paper.study`: the whole study (``dualarm-opt paper``), imported on
  first use because it draws figures, with what it computes beyond the paper
  (:mod:`~dualarm_opt.paper.physics`), its tables (:mod:`~dualarm_opt.paper.tables`), its
  figures (:mod:`~dualarm_opt.paper.figures`) and its report, section by section
  (:mod:`~dualarm_opt.paper.report`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import fields, replace
from typing import Any

from dualarm_opt.mechanism.builtins import BuiltinMechanism, PublishedCounts
from dualarm_opt.mechanism.mechanism import Mechanism
from dualarm_opt.paper.analytic import AnalyticSolver
from dualarm_opt.paper.published import (
    PAPER_BALANCED_COUNT,
    PAPER_CANDIDATE_COUNT,
    PAPER_RANK6_COUNT,
)
from dualarm_opt.paper.robot import (
    PAPER_DEFAULTS,
    PAPER_MIN_SCORE,
    PAPER_PER_ARM,
    RobotParameters,
    paper_mechanism,
)
from dualarm_opt.paper.trajectories import PAPER_TRAJECTORIES, paper_trajectory
from dualarm_opt.solvers.registry import SolverPlugin
from dualarm_opt.trajectory import Trajectory


def _parameters() -> dict[str, float]:
    """The robot's lengths (``l1_mm``, ``m_mm``, ``l2_mm``, ``l3_mm``) and their defaults."""
    default = RobotParameters()
    return {f.name: float(getattr(default, f.name)) for f in fields(RobotParameters)
            if f.name.endswith("_mm")}


def _build(values: Mapping[str, float]) -> Mechanism:
    lengths: dict[str, Any] = dict(values)
    return paper_mechanism(replace(RobotParameters(), **lengths))


#: The robot as a built-in mechanism: the entry point ``paper`` of group
#: ``dualarm_opt.mechanisms`` names it, with its study's defaults
#: (:data:`~dualarm_opt.paper.robot.PAPER_DEFAULTS`).
#:
#: :meta hide-value:
PAPER_PLUGIN = BuiltinMechanism(
    "paper", _build, _parameters,
    PublishedCounts("paper", PAPER_RANK6_COUNT, str(PAPER_PER_ARM), PAPER_BALANCED_COUNT,
                    PAPER_MIN_SCORE, PAPER_CANDIDATE_COUNT), PAPER_DEFAULTS)
#: The closed-form IK, for this robot only: the entry point ``analytic`` of group
#: ``dualarm_opt.solvers`` names it.
ANALYTIC_PLUGIN = SolverPlugin(AnalyticSolver, generic=False)


def paper_z0() -> Trajectory:
    """The arc at Z = 0: the entry point ``z0`` of ``dualarm_opt.trajectories``."""
    return paper_trajectory("z0")


def paper_z1000() -> Trajectory:
    """The arc at Z = 1000 mm: the entry point ``z1000`` of ``dualarm_opt.trajectories``."""
    return paper_trajectory("z1000")


__all__ = [
    "ANALYTIC_PLUGIN",
    "PAPER_DEFAULTS",
    "PAPER_PLUGIN",
    "PAPER_TRAJECTORIES",
    "AnalyticSolver",
    "RobotParameters",
    "paper_mechanism",
    "paper_trajectory",
    "paper_z0",
    "paper_z1000",
]
