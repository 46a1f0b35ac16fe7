"""The candidate schemes of a selection: those of the study defaults, or the caller's, checked."""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence

from dualarm_opt.exceptions import InvalidInputError
from dualarm_opt.mechanism import Mechanism, StudyDefaults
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


def default_candidates(mechanism: Mechanism,
                       defaults: StudyDefaults) -> tuple[InputScheme, ...]:
    """The candidates of a study with these defaults: its split and threshold at its reference.

    The reference is
    :attr:`~dualarm_opt.mechanism.study_defaults.StudyDefaults.reference_configuration`
    (the paper's robot: its initial configuration, the 26 of Table 2 with
    score >= 44; otherwise ``"home"``, which must close the chain: schemes
    of a pose the mechanism cannot take would be no answer).
    """
    check_reference_closes(mechanism, defaults)
    return enumerate_schemes(
        mechanism, mechanism.configuration(defaults.reference_configuration),
        per_limb=defaults.per_limb, min_score=defaults.min_score).candidates


def check_reference_closes(mechanism: Mechanism, defaults: StudyDefaults) -> None:
    """Raise unless the reference configuration exists and closes the chain.

    ``home`` must close: its schemes would otherwise be those of a pose the
    mechanism cannot take; the mechanism's own named poses are as defined.
    """
    q = mechanism.configuration(defaults.reference_configuration)
    if defaults.reference_configuration != "home":
        return
    try:
        mechanism.closure.closed_pose(q)
    except InvalidInputError as exc:
        raise InvalidInputError(
            f"mechanism {mechanism.name!r}: its home configuration does not close the chain "
            f"({exc}); give every limb a closing home, or a [platform] table so that one is "
            "found (dualarm-opt home)") from None
