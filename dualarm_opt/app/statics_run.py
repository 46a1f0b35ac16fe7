"""The ``statics`` workflow: the study's candidates loaded by a payload at one closed configuration.

Without a configuration named, ``home`` if it closes the chain, else the
solved start of the study's trajectory
(:func:`~dualarm_opt.configurations.statics_configuration`).
"""

from __future__ import annotations

from dataclasses import dataclass

from dualarm_opt.app.study import Study
from dualarm_opt.arrays import FloatArray
from dualarm_opt.configurations import statics_configuration
from dualarm_opt.physics.statics import Payload, SchemeStatics, scheme_statics
from dualarm_opt.schemes import InputScheme


@dataclass(frozen=True)
class StaticsRun:
    """Where the statics were taken, and each candidate's loads there.

    Attributes
    ----------
    where
        The configuration in words (its name, or how it was found).
    q
        The configuration, every independent joint [rad] or [mm].
    centre_mm
        The platform's centre there [mm].
    schemes
        The study's candidates.
    statics
        Per candidate, its loads, singularity margin and transmission.
    """

    where: str
    q: FloatArray
    centre_mm: FloatArray
    schemes: tuple[InputScheme, ...]
    statics: tuple[SchemeStatics, ...]


def run_statics(study: Study, payload: Payload, configuration: str | None = None) -> StaticsRun:
    """The statics of the study's candidates under ``payload`` at ``configuration``."""
    mechanism = study.mechanism
    q, where = statics_configuration(mechanism, configuration, study.defaults)
    centre, rotation = mechanism.closure.closed_pose(q)
    schemes = study.candidates()
    statics = scheme_statics(mechanism, schemes, q[None], centre[None], rotation[None], payload)
    return StaticsRun(where, q, centre, schemes, tuple(statics))
