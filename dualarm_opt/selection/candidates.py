"""The candidate schemes of a selection: the mechanism's defaults, or the caller's, checked."""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence

from dualarm_opt.exceptions import InvalidInputError
from dualarm_opt.mechanism import Mechanism
from dualarm_opt.schemes import InputScheme, enumerate_schemes, passive_count


def check_candidates(candidates: Sequence[InputScheme],
                     mechanism: Mechanism) -> tuple[InputScheme, ...]:
    """At least one scheme, none twice, each actuating distinct joints, as many as the mobility."""
    n_joints = mechanism.n_joints
    n_actuated = n_joints - passive_count(mechanism)
    schemes = tuple(candidates)
    if not schemes:
        raise InvalidInputError("candidates: at least one candidate scheme is needed")
    numbers = set(range(1, n_joints + 1))
    for scheme in schemes:
        if not isinstance(scheme, InputScheme):
            raise InvalidInputError(f"candidates must be InputScheme objects, got {scheme!r}")
        joints = set(scheme.joints)
        if len(joints) != n_actuated or not joints <= numbers:
            raise InvalidInputError(
                f"candidate {scheme}: a scheme actuates {n_actuated} distinct joints "
                f"of 1-{n_joints}"
            )
    repeated = [s for s, count in Counter(schemes).items() if count > 1]
    if repeated:
        raise InvalidInputError(f"candidates: scheme {repeated[0]} is listed twice")
    return schemes


def default_candidates(mechanism: Mechanism) -> tuple[InputScheme, ...]:
    """The candidates at the mechanism's reference configuration, with its own defaults.

    The reference is ``Mechanism.reference_configuration``
    (the paper's robot: its initial configuration, the 26 of Table 2 with
    score >= 44; otherwise ``"home"``, which must close the chain: schemes
    of a pose the mechanism cannot take would be no answer).
    """
    check_reference_closes(mechanism)
    return enumerate_schemes(
        mechanism, mechanism.configuration(mechanism.reference_configuration)).candidates


def check_reference_closes(mechanism: Mechanism) -> None:
    """Raise unless the reference configuration closes the chain (a named pose is as defined).

    ``home`` must close: its schemes would otherwise be those of a pose the
    mechanism cannot take.
    """
    if mechanism.reference_configuration != "home":
        return
    try:
        mechanism.closure.closed_pose(mechanism.home_configuration)
    except InvalidInputError as exc:
        raise InvalidInputError(
            f"mechanism {mechanism.name!r}: its home configuration does not close the chain "
            f"({exc}); give every limb a closing home, or a [platform] table so that one is "
            "found (dualarm-opt home)") from None
