"""A dualarm_opt plugin: a Stewart platform 400 mm high, its lift, and an IK solver of its own."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from dualarm_opt.mechanism import Mechanism, StudyDefaults, stewart_mechanism
from dualarm_opt.mechanism.builtins import BuiltinMechanism
from dualarm_opt.solvers import IpoptSolver, LimbKinematics, SolverPlugin
from dualarm_opt.trajectory import Trajectory, line


def build(values: Mapping[str, float]) -> Mechanism:
    """The platform with the parameters in ``values`` changed, the others at their defaults."""
    stewart = stewart_mechanism(**{"height_mm": 400.0, **values})
    return Mechanism("low-stewart", stewart.limbs)


def parameters() -> dict[str, float]:
    """Every numeric parameter and its default (lengths in mm)."""
    return {"base_radius_mm": 500.0, "platform_radius_mm": 300.0, "height_mm": 400.0,
            "stroke": 0.4}


#: The entry point ``low-stewart`` of group ``dualarm_opt.mechanisms``; its studies actuate
#: one joint per leg, follow its lift and may use its own solver.
MECHANISM = BuiltinMechanism("low-stewart", build, parameters, defaults=StudyDefaults(
    per_limb=1, trajectory="low-stewart-lift", solvers=("patient-ipopt",)))


def lift() -> Trajectory:
    """The entry point ``low-stewart-lift``: 40 mm up and sideways, 11 points."""
    return line([0.0, 0.0, 400.0], [20.0, 10.0, 430.0], n_points=11, name="low-stewart-lift")


class PatientIpopt(IpoptSolver):
    """IPOPT with ten times its iteration budget, for this platform only."""

    name = "patient-ipopt"

    def __init__(self, limb: LimbKinematics, **options: Any) -> None:
        super().__init__(limb, **{"max_iter": 2000, **options})


#: The entry point ``patient-ipopt`` of group ``dualarm_opt.solvers``: not generic, so
#: offered only for the mechanisms whose study defaults name it (``low-stewart``'s do).
SOLVER = SolverPlugin(PatientIpopt, generic=False)
