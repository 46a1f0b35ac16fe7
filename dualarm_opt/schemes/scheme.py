"""What an input scheme is and how it is named.

An :class:`.InputScheme` is a set of actuated joints, given as 1-based joint
numbers across the whole mechanism (limb after limb), with its
base-proximity score. Its joints are labelled as the paper's ``S11``-``S27``
(:func:`joint_label`), listed by limb and joint name
(:func:`actuated_by_limb`) or named ``LIMB/JOINT`` (:func:`actuator_names`),
and a per-limb split of actuators is written as ``"4"`` or ``"4+3"``
(:func:`split_text`). :func:`scheme_for` builds the
scheme of a mechanism from its joint numbers (:func:`as_schemes` several,
given as schemes or numbers), :func:`scheme_joint_sets` the
actuated and passive joints of several schemes as index arrays.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from dualarm_opt.exceptions import InvalidInputError
from dualarm_opt.mechanism import Mechanism
from dualarm_opt.schemes.screws import passive_count
from dualarm_opt.schemes.secular import complement_sets


def limb_and_joint(joint: int, limb_sizes: Sequence[int]) -> tuple[int, int]:
    """The 1-based limb and joint within it of a 1-based joint number across the mechanism."""
    bounds = np.cumsum((0, *limb_sizes))
    if not 1 <= joint <= bounds[-1]:
        raise InvalidInputError(f"joint {joint} is not one of 1-{bounds[-1]}")
    limb = int(np.searchsorted(bounds, joint, side="left"))
    return limb, int(joint - bounds[limb - 1])


def joint_label(joint: int, limb_sizes: Sequence[int]) -> str:
    """``S<limb><joint>`` for a 1-based joint number, as the paper's S11-S27.

    With more than 9 limbs or more than 9 joints in a limb the two numbers
    are separated by a dot (``S1.10``).
    """
    limb, within = limb_and_joint(joint, limb_sizes)
    dot = "." if len(limb_sizes) > 9 or max(limb_sizes) > 9 else ""
    return f"S{limb}{dot}{within}"


@dataclass(frozen=True)
class InputScheme:
    """A set of actuated joints, as 1-based joint numbers across the whole mechanism.

    Frozen and hashable, so it can key a dict. Order by :meth:`table_key`.
    :func:`scheme_for` builds one from a mechanism and joint numbers.

    Attributes
    ----------
    joints
        Actuated joints, 1-based, ascending, limb after limb (for the paper's
        robot 1-7 are arm 1 and 8-14 arm 2).
    score
        Base-proximity score (sum of the joint scores).
    limb_sizes
        Independent joints per limb, for labels.
    """

    joints: tuple[int, ...]
    score: int
    limb_sizes: tuple[int, ...] = field(compare=False)

    @property
    def labels(self) -> tuple[str, ...]:
        """Labels of the joints (:func:`joint_label`), as the paper's ``("S12", "S13", ...)``."""
        return tuple(joint_label(j, self.limb_sizes) for j in self.joints)

    @property
    def label(self) -> str:
        """Space-separated paper labels."""
        return " ".join(self.labels)

    @property
    def joints_text(self) -> str:
        """``"2 3 4 7 8 9 10 13"``: the 1-based joints separated by spaces, as tables print them."""
        return " ".join(map(str, self.joints))

    @property
    def positions(self) -> tuple[int, ...]:
        """0-based positions of the actuated joints among the mechanism's joints."""
        return tuple(j - 1 for j in self.joints)

    def table_key(self) -> tuple[int, tuple[int, ...]]:
        """Sort key of the paper's Table 2: by score, then joints descending."""
        return (self.score, tuple(-j for j in self.joints))

    def __str__(self) -> str:
        """Joints and score, as in Table 2."""
        return f"{self.joints_text} ({self.score})"


def split_text(per_limb: Sequence[int]) -> str:
    """Actuators per limb as text: ``"4"`` when every limb has 4, else ``"4+3"``."""
    return str(per_limb[0]) if len(set(per_limb)) == 1 else "+".join(map(str, per_limb))


def scheme_for(mechanism: Mechanism, joints: Iterable[int]) -> InputScheme:
    """The scheme of ``mechanism`` actuating ``joints`` (1-based numbers), with its score.

    Raises :class:`~dualarm_opt.exceptions.InvalidInputError` naming the problem when a joint number
    is out of range or repeated.
    """
    chosen = tuple(sorted(int(j) for j in joints))
    n = mechanism.n_joints
    if len(set(chosen)) != len(chosen) or not all(1 <= j <= n for j in chosen):
        raise InvalidInputError(f"scheme joints {list(chosen)}: distinct joint numbers "
                                f"1-{n} of mechanism {mechanism.name!r} are needed")
    scores = mechanism.joint_scores
    return InputScheme(chosen, sum(scores[j - 1] for j in chosen), mechanism.limb_sizes)


def as_schemes(mechanism: Mechanism, schemes: Iterable[object]) -> tuple[InputScheme, ...]:
    """Schemes as :class:`~dualarm_opt.schemes.scheme.InputScheme`; joint numbers converted.

    Each item is an ``InputScheme`` or a sequence of 1-based joint numbers
    (``(1, 2, 5, 7, 8, 9, 10, 13)``), built with
    :func:`scheme_for`; anything else is an
    :class:`~dualarm_opt.exceptions.InvalidInputError` naming it.
    """
    if isinstance(schemes, InputScheme | str) or not isinstance(schemes, Iterable):
        raise InvalidInputError(f"schemes must be a sequence of schemes, got "
                                f"{type(schemes).__name__}")
    out = []
    for scheme in schemes:
        if isinstance(scheme, InputScheme):
            out.append(scheme)
            continue
        try:
            numbers = [int(j) for j in scheme if float(j) == int(j)]  # type: ignore[attr-defined]
            if len(numbers) != len(scheme):  # type: ignore[arg-type]
                raise ValueError
        except (TypeError, ValueError):
            raise InvalidInputError(f"a scheme must be an InputScheme or a sequence of joint "
                                    f"numbers, got {scheme!r}") from None
        out.append(scheme_for(mechanism, numbers))
    return tuple(out)


def actuated_by_limb(mechanism: Mechanism, scheme: InputScheme) -> dict[str, list[str]]:
    """The scheme's actuated joints by limb name and joint name, every limb listed."""
    names = [(limb.name, joint.name) for limb in mechanism.limbs
             for joint in limb.independent_joints]
    out: dict[str, list[str]] = {limb.name: [] for limb in mechanism.limbs}
    for j in scheme.joints:
        limb, joint = names[j - 1]
        out[limb].append(joint)
    return out


def actuator_names(mechanism: Mechanism, joints: Sequence[int]) -> list[str]:
    """``LIMB/JOINT`` of each 1-based joint number."""
    names = [f"{limb.name}/{joint.name}" for limb in mechanism.limbs
             for joint in limb.independent_joints]
    return [names[j - 1] for j in joints]


def scheme_joint_sets(
    mechanism: Mechanism, schemes: Sequence[InputScheme]
) -> tuple[np.ndarray[Any, np.dtype[np.intp]], np.ndarray[Any, np.dtype[np.intp]]]:
    """The 0-based actuated and passive joints of each scheme, (m, n_A) and (m, n_P).

    ``n_P`` is :func:`~dualarm_opt.schemes.screws.passive_count` and ``n_A``
    the other joints of ``mechanism``. Raises :class:`~dualarm_opt.exceptions.InvalidInputError`
    unless every scheme actuates exactly ``n_A`` distinct joints of it.

    Examples
    --------
    >>> from dualarm_opt.paper import paper_mechanism
    >>> paper = paper_mechanism()
    >>> actuated, passive = scheme_joint_sets(paper, [scheme_for(paper, range(1, 9))])
    >>> actuated.tolist(), passive.tolist()
    ([[0, 1, 2, 3, 4, 5, 6, 7]], [[8, 9, 10, 11, 12, 13]])
    """
    n = mechanism.n_joints
    n_passive = passive_count(mechanism)
    n_actuated = n - n_passive
    wrong = InvalidInputError(f"every scheme must actuate exactly {n_actuated} of the {n} "
                              "joints")
    joints = [s.joints for s in schemes]
    if any(len(j) != n_actuated for j in joints):
        raise wrong
    actuated = np.array(joints, dtype=np.intp).reshape(len(schemes), n_actuated) - 1
    ordered = np.sort(actuated, axis=1)
    if actuated.size and (ordered[:, 0].min() < 0 or ordered[:, -1].max() >= n
                          or (np.diff(ordered, axis=1) == 0).any()):
        raise wrong  # a joint twice, or one the mechanism does not have
    return actuated, complement_sets(actuated, n)


def table_order(joints: np.ndarray[Any, Any], scores: np.ndarray[Any, Any]) -> np.ndarray[Any, Any]:
    """The order of schemes, given as rows of joints (m, k) and scores (m,), in Table 2's.

    That of :meth:`InputScheme.table_key` (by score, then joints descending),
    sorted by numpy.
    """
    return np.lexsort((*(-joints[:, k] for k in range(joints.shape[1] - 1, -1, -1)), scores))
