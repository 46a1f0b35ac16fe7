"""How a study of a mechanism runs when its caller names nothing: its study defaults.

A :class:`~dualarm_opt.mechanism.mechanism.Mechanism` is a model: its limbs,
their kinematics and its named configurations. The choices a study makes for
it by default (the split of a balanced scheme, the candidates' threshold, the
trajectory, the configuration the candidates come from, and the solvers that
apply to it alone) are stated where the mechanism is offered: a built-in's
:class:`~dualarm_opt.mechanism.builtins.registry.BuiltinMechanism`, a
mechanism file's ``[selection]`` table
(:func:`~dualarm_opt.mechanism.file.load_study_defaults`).
:func:`~dualarm_opt.mechanism.builtins.registry.get_study_defaults` gives them
by the mechanism's name or file, as
:func:`~dualarm_opt.mechanism.builtins.registry.get_mechanism` gives the mechanism.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from dualarm_opt.checks import is_integer
from dualarm_opt.exceptions import InvalidParameterError


@dataclass(frozen=True)
class StudyDefaults:
    """The defaults of a study of one mechanism (every one may be given instead).

    Attributes
    ----------
    per_limb
        Actuators per limb of a balanced scheme: one count for every limb, or
        one per limb summing to the mobility (``(4, 3)``); None: the mobility
        divided equally over the limbs.
    min_score
        The candidates' threshold on the score (0: none).
    trajectory
        Name of the trajectory a study follows when none is given (see
        :func:`~dualarm_opt.trajectory.get_trajectory`); None: it must be given.
    reference_configuration
        The named configuration whose balanced schemes are the candidates
        (``"home"``; the paper's robot: its initial configuration).
    solvers
        Names of registered IK solvers that apply to this mechanism alone (a
        closed form of its limbs, such as the paper robot's ``analytic``),
        offered besides the generic ones
        (:func:`~dualarm_opt.solvers.registry.solvers_for`).

    Raises
    ------
    ~dualarm_opt.exceptions.InvalidParameterError
        When a value has the wrong type, naming the attribute.
    """

    per_limb: int | tuple[int, ...] | None = None
    min_score: int = 0
    trajectory: str | None = None
    reference_configuration: str = "home"
    solvers: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        per_limb = self.per_limb
        if isinstance(per_limb, Sequence) and not isinstance(per_limb, str):
            if not per_limb or not all(is_integer(c) for c in per_limb):
                raise InvalidParameterError(f"per_limb must be a count or counts per limb, "
                                            f"got {per_limb!r}")
            object.__setattr__(self, "per_limb", tuple(int(c) for c in per_limb))
        elif per_limb is not None:
            if not is_integer(per_limb):
                raise InvalidParameterError(f"per_limb must be a count or counts per limb, "
                                            f"got {per_limb!r}")
            object.__setattr__(self, "per_limb", int(per_limb))
        if not is_integer(self.min_score):
            raise InvalidParameterError(f"min_score must be an integer, got {self.min_score!r}")
        if self.trajectory is not None and not isinstance(self.trajectory, str):
            raise InvalidParameterError(f"trajectory must be a name or None, got "
                                        f"{self.trajectory!r}")
        if not isinstance(self.reference_configuration, str):
            raise InvalidParameterError(f"reference_configuration must be a name, got "
                                        f"{self.reference_configuration!r}")
        solvers = self.solvers
        if (isinstance(solvers, str) or not isinstance(solvers, Sequence)
                or not all(isinstance(s, str) for s in solvers)):
            raise InvalidParameterError(f"solvers must be solver names, got {solvers!r}")
        object.__setattr__(self, "solvers", tuple(solvers))
