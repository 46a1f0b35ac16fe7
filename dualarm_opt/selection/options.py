"""Every option of a selection in one object, checked in one place when it is made."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, fields, replace
from typing import Any

from dualarm_opt.checks import registered_names, seed_tuple
from dualarm_opt.cluster import worker_count
from dualarm_opt.exceptions import InvalidParameterError
from dualarm_opt.mechanism import Mechanism, StudyDefaults
from dualarm_opt.physics.dynamics import Motors
from dualarm_opt.physics.motion import check_difference
from dualarm_opt.physics.statics import Payload
from dualarm_opt.schemes import InputScheme
from dualarm_opt.selection.candidates import check_candidates, default_candidates
from dualarm_opt.selection.criteria import check_criteria, check_payload_needed, check_weights
from dualarm_opt.selection.ranking import DEFAULT_TIE_RTOL, check_tie_rtol
from dualarm_opt.solvers import SOLVERS, LimbSolvers, check_solver_for, check_solver_options


def check_solver_names(solvers: Sequence[str]) -> tuple[str, ...]:
    """At least one registered solver name, none twice."""
    return registered_names("solver", solvers, SOLVERS)


@dataclass(frozen=True)
class SelectionOptions:
    """How to select: solvers, candidates, seeds, tolerances, criteria and how to run.

    Every option is checked when the object is made (the candidates, which
    depend on the mechanism, by :meth:`candidates_for`); the solver names,
    seeds, criteria and worker count are kept as tuples and an int.

    Attributes
    ----------
    solvers
        Registered solver names.
    candidates
        Schemes to compare; default
        :func:`~dualarm_opt.selection.candidates.default_candidates` of
        ``study_defaults``.
    seeds
        Seeds of the stochastic solvers; deterministic solvers run once.
    difference
        ``"forward"`` (eq. 14) or ``"central"``.
    tie_rtol
        Relative tolerance under which two values (Q or a criterion) tie.
    solver_options
        Per solver name, keyword options for its constructor.
    workers
        Processes to spread the trajectory solves over (one per solver and
        seed); results do not depend on it.
    progress
        Called once per solved trajectory point (with several workers, for
        all points of a run when the run ends).
    criteria
        Names in :data:`~dualarm_opt.selection.criteria.CRITERIA`, evaluated
        for every candidate along each run's path (the runs'
        ``criteria``); their order is the lexicographic order of the
        recommendation. The default, the paper's Q alone, computes no statics.
    payload
        What the platform carries; needed by the load criteria
        (``peak_torque``, ``rms_torque``, ``peak_power``).
    weights
        Per criterion, a non-negative weight: the recommendation is then the
        smallest weighted sum of the criteria normalised to [0, 1] instead of
        the lexicographic order.
    limb_solvers
        Solvers already built for the mechanism with the same options, by
        solver name (:func:`~dualarm_opt.solvers.registry.make_limb_solvers`), reused
        instead of building new ones when the solves run in this process (a
        sweep worker keeps them across its tasks).
    motors
        The motors the dynamic criteria (``dyn_peak_torque``, ...) put on
        every actuated joint (default none).
    study_defaults
        The mechanism's study defaults: the default candidates are theirs, and
        a solver for one mechanism alone must be one of theirs
        (:func:`~dualarm_opt.solvers.registry.check_solver_for`). Default the
        generic ones (at home, the equal split, no threshold); a mechanism's
        own come from
        :func:`~dualarm_opt.mechanism.builtins.registry.get_study_defaults`
        (the paper robot's give the 26 candidates of Table 2, score >= 44).
    """

    solvers: Sequence[str] = ("pso", "ipopt")
    candidates: Sequence[InputScheme] | None = None
    seeds: Sequence[int] = (0,)
    difference: str = "forward"
    tie_rtol: float = DEFAULT_TIE_RTOL
    solver_options: Mapping[str, Mapping[str, Any]] | None = None
    workers: int = 1
    progress: Callable[[int], None] | None = None
    criteria: Sequence[str] = ("q_paper",)
    payload: Payload | None = None
    weights: Mapping[str, float] | None = None
    limb_solvers: Mapping[str, LimbSolvers] | None = None
    motors: Motors | None = None
    study_defaults: StudyDefaults = field(default_factory=StudyDefaults)

    def __post_init__(self) -> None:
        object.__setattr__(self, "workers", worker_count(self.workers))
        object.__setattr__(self, "solvers", check_solver_names(self.solvers))
        check_difference(self.difference)
        check_tie_rtol(self.tie_rtol)
        object.__setattr__(self, "criteria", check_criteria(self.criteria))
        payload = self.payload
        if payload is not None and not isinstance(payload, Payload):
            raise InvalidParameterError(
                f"payload must be a Payload, got {type(payload).__name__}")
        check_payload_needed(self.criteria, payload is not None and not payload.is_zero)
        if self.motors is not None and not isinstance(self.motors, Motors):
            raise InvalidParameterError(f"motors must be Motors, got {type(self.motors).__name__}")
        if not isinstance(self.study_defaults, StudyDefaults):
            raise InvalidParameterError(f"study_defaults must be StudyDefaults, got "
                                        f"{type(self.study_defaults).__name__}")
        if self.weights is not None:
            check_weights(self.weights, self.criteria)
        object.__setattr__(self, "seeds", seed_tuple(self.seeds))
        for name in self.solvers:
            check_solver_options(name, self.options_of(name))

    def options_of(self, solver: str) -> dict[str, Any]:
        """The constructor options of ``solver`` (none when not given)."""
        return dict((self.solver_options or {}).get(solver, {}))

    def candidates_for(self, mechanism: Mechanism) -> tuple[InputScheme, ...]:
        """The candidates, checked against ``mechanism`` (by default the study defaults')."""
        candidates = (default_candidates(mechanism, self.study_defaults)
                      if self.candidates is None else self.candidates)
        return check_candidates(candidates, mechanism)

    def check_solvers_for(self, mechanism: Mechanism) -> None:
        """Raise unless every solver is offered for ``mechanism`` by the study defaults."""
        for name in self.solvers:
            check_solver_for(name, mechanism, self.study_defaults)


def selection_options(options: SelectionOptions | None,
                      changes: Mapping[str, Any]) -> SelectionOptions:
    """``options`` (default :class:`.SelectionOptions`) with ``changes`` applied, by field name."""
    if options is not None and not isinstance(options, SelectionOptions):
        raise InvalidParameterError(
            f"options must be a SelectionOptions, got {type(options).__name__} (name every "
            "other option, such as solvers=(...))")
    names = [f.name for f in fields(SelectionOptions)]
    unknown = [name for name in changes if name not in names]
    if unknown:
        raise InvalidParameterError(f"unknown selection option {unknown[0]!r}; the options: "
                                    f"{', '.join(names)}")
    return SelectionOptions(**changes) if options is None else replace(options, **changes)
