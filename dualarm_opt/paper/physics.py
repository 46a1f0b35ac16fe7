"""What the paper study adds to the paper's physics: a payload, motors and criteria beside Q.

The paper ranks the candidates by Q alone. The study also evaluates, along
each trajectory and under the exact solver, the physical criteria
:data:`BEYOND_CRITERIA` (:mod:`dualarm_opt.physics.statics`) under the payload
:data:`PAPER_PAYLOAD`, with their Pareto set and the recommended scheme
(:mod:`dualarm_opt.selection.criteria`), and each candidate's actuator forces
with the model's stated masses and the motors :data:`PAPER_MOTORS`
(:func:`scheme_forces`).
"""

from __future__ import annotations

from collections.abc import Mapping

from dualarm_opt.exceptions import InvalidParameterError
from dualarm_opt.mechanism import Mechanism
from dualarm_opt.physics.dynamics import ChainDynamics, Motors, SchemeDynamics
from dualarm_opt.physics.statics import Payload
from dualarm_opt.selection import CriteriaResult, SelectionResult

#: The payload beyond the paper: 50 kg at the platform centre.
PAPER_PAYLOAD = Payload(mass_kg=50.0)
#: The criteria of the Pareto set and the recommendation, in lexicographic order.
BEYOND_CRITERIA = ("q_paper", "peak_torque", "singularity_margin")
#: The motors of the dynamics: 3 kg on every actuated joint, no rotor inertia.
PAPER_MOTORS = Motors(mass_kg=3.0)


def reference_criteria(result: SelectionResult) -> CriteriaResult:
    """The physical criteria under the solver the study reports, the result's reference.

    The solver is :attr:`~dualarm_opt.selection.select.SelectionResult.reference`'s.
    """
    criteria = result.reference.criteria
    if criteria is None or not criteria.statics:
        raise InvalidParameterError("the selection was run without the physical criteria "
                                    f"({', '.join(BEYOND_CRITERIA)}) and a payload")
    return criteria


def scheme_forces(mechanism: Mechanism,
                  selections: Mapping[str, SelectionResult]) -> dict[str, list[SchemeDynamics]]:
    """Per trajectory, every candidate's dynamics along the exact solver's path."""
    chain = ChainDynamics(mechanism)
    return {traj: chain.scheme_dynamics(result.candidates, result.reference.ik.q,
                                        result.trajectory.times_s, PAPER_PAYLOAD, PAPER_MOTORS)
            for traj, result in selections.items()}
