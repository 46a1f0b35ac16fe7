"""The solver registry: solvers by name, which mechanisms they serve, built once per chain.

The solvers come from the entry points of group ``dualarm_opt.solvers``
(:mod:`dualarm_opt.plugins`), each naming a :class:`SolverPlugin`: a solver
class and whether it is generic. ``pso``, ``ipopt``, ``exact`` and ``qp`` are
generic: they work on any chain. A solver for one mechanism alone (a closed form of its
limbs) is not, and is offered only for the mechanisms whose study defaults name it
(:attr:`StudyDefaults.solvers <dualarm_opt.mechanism.study_defaults.StudyDefaults.solvers>`:
the paper robot's ``analytic``, an entry point of :mod:`dualarm_opt.paper`);
:func:`check_solver_for` refuses it for the others. :func:`register_solver` adds one
in this process.

>>> from dualarm_opt.mechanism import get_mechanism, get_study_defaults
>>> sorted(SOLVERS)
['analytic', 'exact', 'ipopt', 'pso', 'qp']
>>> solvers_for(get_study_defaults("stewart"))
('exact', 'ipopt', 'pso', 'qp')
>>> try:
...     check_solver_for("analytic", get_mechanism("stewart"), get_study_defaults("stewart"))
... except InvalidParameterError as exc:
...     print(str(exc)[:60])
solver 'analytic' is not offered for mechanism 'stewart' (it
"""


from __future__ import annotations

import inspect
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from dualarm_opt.exceptions import InvalidParameterError, UnknownNameError
from dualarm_opt.kinematics import LimbKinematics
from dualarm_opt.mechanism.limb import Limb
from dualarm_opt.mechanism.limb_model import LimbModel
from dualarm_opt.mechanism.mechanism import Mechanism
from dualarm_opt.mechanism.study_defaults import StudyDefaults
from dualarm_opt.plugins import Registry, what
from dualarm_opt.solvers.base import IKSolver
from dualarm_opt.solvers.exact import ExactSolver
from dualarm_opt.solvers.ipopt import IpoptSolver
from dualarm_opt.solvers.pso import PsoSolver
from dualarm_opt.solvers.qp import QpSolver
from dualarm_opt.solvers.trajectory_ik import (
    LimbSolvers,
)


@dataclass(frozen=True)
class SolverPlugin:
    """A solver as the registry holds it, and as an entry point of ``dualarm_opt.solvers`` names it.

    Attributes
    ----------
    solver
        The :class:`~dualarm_opt.solvers.base.IKSolver` subclass; its ``name``
        is the entry point's.
    generic
        Whether it works on any chain; if not, it is offered only for the
        mechanisms whose study defaults name it (:func:`solvers_for`).
    """

    solver: type[IKSolver]
    generic: bool = False


#: ``pso`` as a plugin (generic): the entry point ``pso`` names it.
PSO_PLUGIN = SolverPlugin(PsoSolver, generic=True)
#: ``ipopt`` as a plugin (generic): the entry point ``ipopt`` names it.
IPOPT_PLUGIN = SolverPlugin(IpoptSolver, generic=True)
#: ``exact`` as a plugin (generic): the entry point ``exact`` names it.
EXACT_PLUGIN = SolverPlugin(ExactSolver, generic=True)
#: ``qp`` as a plugin (generic): the entry point ``qp`` names it.
QP_PLUGIN = SolverPlugin(QpSolver, generic=True)


def solver_plugin(name: str, loaded: object) -> SolverPlugin:
    """``loaded``, the object of the entry point ``name``, as a registered solver.

    Raises
    ------
    TypeError
        Unless it is a :class:`SolverPlugin` whose solver, an
        :class:`~dualarm_opt.solvers.base.IKSolver` subclass, is named ``name``.
    """
    if not isinstance(loaded, SolverPlugin):
        raise TypeError(f"it must name a SolverPlugin, got {what(loaded)} (a SolverPlugin "
                        "holds a solver class and whether it is generic)")
    if not (isinstance(loaded.solver, type) and issubclass(loaded.solver, IKSolver)):
        raise TypeError(f"its solver must be an IKSolver subclass, got {loaded.solver!r}")
    if loaded.solver.name != name:
        raise TypeError(f"its solver is named {loaded.solver.name!r}, not {name!r}")
    return loaded


#: Every registered solver by name (a read-only mapping): the entry points of group
#: ``dualarm_opt.solvers``, loaded on first read, then those of :func:`register_solver`.
SOLVER_PLUGINS: Registry[SolverPlugin] = Registry("solver", solver_plugin)


class _SolverClasses(Mapping[str, type[IKSolver]]):
    """The solver classes of :data:`SOLVER_PLUGINS` by name."""

    def __getitem__(self, name: str) -> type[IKSolver]:
        return SOLVER_PLUGINS[name].solver

    def __contains__(self, name: object) -> bool:
        return name in SOLVER_PLUGINS

    def __iter__(self) -> Iterator[str]:
        return iter(SOLVER_PLUGINS)

    def __len__(self) -> int:
        return len(SOLVER_PLUGINS)

    def __repr__(self) -> str:
        return f"<solver classes of {SOLVER_PLUGINS!r}>"


#: Registered solver classes by name (a read-only mapping over :data:`SOLVER_PLUGINS`).
SOLVERS: Mapping[str, type[IKSolver]] = _SolverClasses()


def generic_solvers() -> tuple[str, ...]:
    """The registered solvers that work on any chain, in the registry's order."""
    return tuple(name for name, plugin in SOLVER_PLUGINS.items() if plugin.generic)


def register_solver(cls: type[IKSolver], *, generic: bool = False) -> None:
    """Register ``cls`` by its :attr:`~dualarm_opt.solvers.base.IKSolver.name` in this process.

    Without ``generic`` it is offered only for the mechanisms whose study
    defaults name it (:func:`solvers_for`). A package's solver reaches every process (a
    sweep's workers, the command line) as an entry point instead (see
    :mod:`dualarm_opt.plugins`).

    Raises
    ------
    ~dualarm_opt.exceptions.InvalidParameterError
        When a solver of that name is registered already.
    """
    SOLVER_PLUGINS.add(cls.name, SolverPlugin(cls, generic), f"register_solver({cls.__qualname__})")


def is_stochastic(name: str) -> bool:
    """Whether the registered solver ``name`` depends on the seed (it is run once per seed).

    Raises
    ------
    ~dualarm_opt.exceptions.UnknownNameError
        For a name no solver is registered under.
    """
    if name not in SOLVERS:
        raise UnknownNameError("solver", name, SOLVERS)
    return SOLVERS[name].stochastic


def reference_solver(names: Sequence[str]) -> str:
    """The solver whose solution serves as the reference: the first exact one, else the first.

    An exact (seed-independent) solver's joint paths are the same in every
    run, so checks along them (singularity, statics) do not depend on a seed.
    """
    return next((n for n in names if not is_stochastic(n)), names[0])


def solvers_for(defaults: StudyDefaults) -> tuple[str, ...]:
    """The registered solvers a study with these defaults offers: the generic ones, then its own.

    Its own are the registered ones of
    :attr:`~dualarm_opt.mechanism.study_defaults.StudyDefaults.solvers`.
    """
    generic = generic_solvers()
    own = [name for name in defaults.solvers if name in SOLVERS and name not in generic]
    return (*generic, *own)


def check_solver_for(name: str, mechanism: Mechanism, defaults: StudyDefaults) -> None:
    """Raise unless ``name`` is registered and offered for ``mechanism`` (:func:`solvers_for`).

    ``defaults`` are the mechanism's study defaults.
    """
    if name not in SOLVERS:
        raise UnknownNameError("solver", name, SOLVERS)
    offered = solvers_for(defaults)
    if name not in offered:
        raise InvalidParameterError(
            f"solver {name!r} is not offered for mechanism {mechanism.name!r} (it applies only "
            f"to the mechanisms that declare it); its solvers: {', '.join(offered)}")


def make_solver(name: str, limb: LimbKinematics, **options: Any) -> IKSolver:
    """Build the solver registered as ``name`` for one limb (a limb model).

    Raises :class:`~dualarm_opt.exceptions.UnknownNameError`, listing the
    registered names, for an unknown ``name``.
    """
    check_solver_options(name, options)
    return SOLVERS[name](limb, **options)


def make_limb_solvers(name: str, mechanism: Mechanism, **options: Any) -> LimbSolvers:
    """The solver registered as ``name`` for every limb of ``mechanism``, built once.

    Limbs with the same chain share one solver. For
    :func:`~dualarm_opt.solvers.trajectory_ik.solve_trajectory`. A solver
    refuses a limb it cannot solve; whether a study offers it for the
    mechanism is :func:`check_solver_for`'s question.
    """
    return SolverCache().limb_solvers(name, mechanism, **options)


class SolverCache:
    """IK solvers built once and shared by every limb of the same chain, across mechanisms.

    A solver works in its limb's base frame, so it serves any limb with the
    same joints (:meth:`~dualarm_opt.mechanism.limb.Limb.same_chain`) and
    characteristic length, whatever the limb's base and grasp poses and home
    (which the solvers do not use: a trajectory starts where its caller says):
    the two arms of one robot, or the same arms in every design of a sweep
    over base spacing and grasp width. The solvers keep no state
    between solves, so a shared solver gives the results of a new one. At
    most ``max_solvers`` are kept, the oldest dropped first.
    """

    def __init__(self, max_solvers: int = 32) -> None:
        self.max_solvers = max_solvers
        self._built: list[tuple[str, tuple[tuple[str, Any], ...], Limb, float, IKSolver]] = []

    def limb_solvers(self, name: str, mechanism: Mechanism, **options: Any) -> LimbSolvers:
        """The solver registered as ``name`` for every limb of ``mechanism``."""
        check_solver_options(name, options)
        key = tuple(sorted(options.items()))
        length = mechanism.characteristic_length_mm
        solvers = []
        for i, limb in enumerate(mechanism.limbs):
            solver = next((s for n, k, other, reach, s in self._built
                           if n == name and k == key and reach == length
                           and other.same_chain(limb)), None)
            if solver is None:
                solver = make_solver(name, LimbModel(mechanism, i), **options)
                self._built.append((name, key, limb, length, solver))
                del self._built[:-self.max_solvers]
            solvers.append(solver)
        return LimbSolvers(mechanism, tuple(solvers))


def check_solver_options(name: str, options: Mapping[str, Any]) -> None:
    """Raise if ``name`` is not a registered solver or an option name is not one of its own."""
    if name not in SOLVERS:
        raise UnknownNameError("solver", name, SOLVERS)
    allowed = solver_option_names(name)
    unknown = sorted(set(options) - set(allowed))
    if unknown:
        raise InvalidParameterError(
            f"unknown option {unknown[0]!r} for solver {name!r}; available: {', '.join(allowed)}"
        )


def solver_option_names(name: str) -> tuple[str, ...]:
    """The keyword options the solver registered as ``name`` accepts, sorted."""
    names: set[str] = set()
    for cls in SOLVERS[name].__mro__:
        if cls is object or "__init__" not in vars(cls):
            continue
        names.update(p.name for p in inspect.signature(vars(cls)["__init__"]).parameters.values()
                     if p.kind is inspect.Parameter.KEYWORD_ONLY)
    return tuple(sorted(names))
