"""A mechanism as a command opens it: at its home, with its study defaults.

Every analysis command names a mechanism (a built-in or a mechanism file);
:func:`open_study` builds it, finds its home when it needs one, and looks up
its study defaults
(:func:`~dualarm_opt.mechanism.builtins.registry.get_study_defaults`). A
:class:`Study` then applies the defaults wherever a command leaves a choice
open: the trajectory, the reference configuration's candidates, the solvers
it offers.
"""

from __future__ import annotations

from dataclasses import dataclass

from dualarm_opt.app.progress import Progress, no_progress
from dualarm_opt.configurations import mechanism_trajectory
from dualarm_opt.exceptions import InvalidParameterError
from dualarm_opt.home import at_found_home
from dualarm_opt.mechanism import (
    BUILTIN_MECHANISMS,
    Mechanism,
    StudyDefaults,
    get_mechanism,
    get_study_defaults,
)
from dualarm_opt.mechanism.builtins import PublishedCounts
from dualarm_opt.mechanism.tree import is_tree_spec
from dualarm_opt.schemes import InputScheme
from dualarm_opt.selection import default_candidates
from dualarm_opt.solvers import LimbSolvers, check_solver_for, make_limb_solvers
from dualarm_opt.trajectory import MIN_POINTS, Trajectory


@dataclass(frozen=True)
class Study:
    """A mechanism at its home, its study defaults, and what its source publishes.

    Attributes
    ----------
    mechanism
        The mechanism, at a found home if it needed one.
    defaults
        Its study defaults.
    published
        The counts a built-in's source publishes, if any
        (:attr:`~dualarm_opt.mechanism.builtins.registry.BuiltinMechanism.published`).
    """

    mechanism: Mechanism
    defaults: StudyDefaults
    published: PublishedCounts | None = None

    def trajectory(self, name: str | None, min_points: int = MIN_POINTS,
                   duration_s: float | None = None) -> Trajectory:
        """The trajectory ``name`` (a name or a file; None: the defaults'), retimed if asked.

        See :func:`~dualarm_opt.configurations.mechanism_trajectory`.
        """
        return mechanism_trajectory(self.mechanism, name, self.defaults, min_points, duration_s)

    def candidates(self) -> tuple[InputScheme, ...]:
        """The candidate schemes of the defaults.

        See :func:`~dualarm_opt.selection.candidates.default_candidates`.
        """
        return default_candidates(self.mechanism, self.defaults)

    def limb_solvers(self, solver: str) -> LimbSolvers:
        """The solver ``solver`` for every limb, if the study offers it.

        See :func:`~dualarm_opt.solvers.registry.check_solver_for`.
        """
        check_solver_for(solver, self.mechanism, self.defaults)
        return make_limb_solvers(solver, self.mechanism)


def open_study(spec: str, progress: Progress = no_progress) -> Study:
    """The study of the mechanism ``spec`` names: a built-in's name or a file ``FILE.toml``.

    A mechanism with a platform pose and no limb homes gets the home
    :func:`~dualarm_opt.home.search.find_home` finds for it (one ``progress``
    step per limb); given homes must agree with a given platform pose. A tree
    with loop closures (a robot folder or a tree file) is refused with a line
    saying which workflows take one.
    """
    if is_tree_spec(spec):
        raise InvalidParameterError(
            f"{spec} is a tree with loop closures: schemes, home, ik, fk and select take one; "
            "this one takes a limbs-and-platform mechanism (a built-in or a mechanism file)")
    mechanism = get_mechanism(spec)
    if mechanism.platform_home is None or mechanism.limb_homes_given:
        mechanism = at_found_home(mechanism)
    else:
        with progress(len(mechanism.limbs), "home search", "limb") as step:
            mechanism = at_found_home(mechanism, progress=step)
    builtin = BUILTIN_MECHANISMS.get(spec)
    return Study(mechanism, get_study_defaults(spec),
                 None if builtin is None else builtin.published)
