"""JSON and text forms of schemes and of an enumeration (``dualarm-opt schemes``)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from dualarm_opt.mechanism import Mechanism
from dualarm_opt.mechanism.builtins import PublishedCounts
from dualarm_opt.schemes import (
    SENSITIVE_GAP,
    InputScheme,
    RankedSchemes,
    SchemeCountEstimate,
    SchemeEnumeration,
    actuated_by_limb,
    split_text,
)


def json_number(value: float) -> float | None:
    """A float for JSON: None where it is infinite (a singular scheme) or NaN."""
    return float(value) + 0.0 if np.isfinite(value) else None  # + 0.0: no -0.0


def scheme_json(scheme: InputScheme, mechanism: Mechanism, **extra: Any) -> dict[str, Any]:
    """JSON form of a scheme: 1-based joints, labels, joints by limb name, score, extra fields."""
    return {"joints": list(scheme.joints), "labels": list(scheme.labels),
            "by_limb": actuated_by_limb(mechanism, scheme), "score": scheme.score, **extra}


def scheme_table(
    schemes: Sequence[InputScheme], extra: Mapping[str, Sequence[str]] | None = None
) -> str:
    """Plain-text table of schemes: joints, paper labels, score and extra columns."""
    extra = extra or {}
    header = f"{'#':>3}  {'joints':<27}  {'labels':<31}  {'score':>5}"
    header += "".join(f"  {name:>14}" for name in extra)
    lines = [header, "-" * len(header)]
    for k, s in enumerate(schemes):
        joints = " ".join(f"{j:>2}" for j in s.joints)
        row = f"{k + 1:>3}  {joints:<27}  {s.label:<31}  {s.score:>5}"
        row += "".join(f"  {values[k]:>14}" for values in extra.values())
        lines.append(row)
    return "\n".join(lines)


def left_out_line(left_out: int, what: str, hint: str) -> list[str]:
    """The last line of a shortened table: how many rows it leaves out and how to see them."""
    return [f"... and {left_out} more {what} ({hint})"] if left_out > 0 else []


#: Balanced schemes ``schemes`` lists without ``--all`` or ``--top``.
LISTED_SCHEMES = 60


def best_schemes(schemes: Sequence[InputScheme], top: int) -> list[InputScheme]:
    """The ``top`` best of ``schemes`` by score: the highest first, ties in their given order.

    The score is the paper's base proximity (the closer a joint is to the
    base, the higher its score), so the best scheme is the one of the
    highest score. Given in Table 2 order (lowest score first), ties keep
    Table 2's order.
    """
    return sorted(schemes, key=lambda s: -s.score)[:top]  # sorted is stable


def _listing(result: SchemeEnumeration, limit: int | None,
             top: int | None) -> tuple[str, list[InputScheme]]:
    """The heading and the schemes of the listing: the ``top`` best, or Table 2's first."""
    total = len(result.balanced)
    if top is None:
        shown = list(result.balanced if limit is None else result.balanced[:limit])
        return "Balanced schemes (Table 2 order):", shown
    shown = best_schemes(result.balanced, top)
    which = f"the {len(shown)} best of {total}" if len(shown) < total else f"all {total}"
    return (f"Balanced schemes, {which} by score (highest first, ties in Table 2 order):",
            shown)


def enumeration_summary(result: SchemeEnumeration, published: PublishedCounts | None = None,
                        rank: int = 6, limit: int | None = LISTED_SCHEMES,
                        top: int | None = None) -> str:
    """Counts and Table-2-like listing of an enumeration, beside ``published`` counts if given.

    ``rank`` is the rank a valid passive set has: 6 (k - 1) for k limbs.
    Without ``top``, the first ``limit`` balanced schemes in Table 2 order
    are listed (None: all); with ``top``, the ``top`` best by score
    (:func:`best_schemes`). A last line says how many are left out.
    """
    notes = ["", "", ""]
    if published is not None:
        notes = [f"   ({published.source}: {published.valid_count})",
                 f"   ({published.source}, {published.split} per limb: "
                 f"{published.balanced_count})",
                 f"   ({published.source}, >= {published.min_score}: "
                 f"{published.candidate_count})"]
    lines = [
        f"passive sets tried:    {result.n_subsets}",
        f"rank-{rank} passive sets:   {result.valid_count}{notes[0]}",
        f"balanced ({split_text(result.per_limb)} per limb):  {len(result.balanced)}{notes[1]}",
        f"candidates (>= {result.min_score}):   {len(result.candidates)}{notes[2]}",
    ]
    if not result.balanced:
        return "\n".join([*lines, "", "No balanced scheme is valid at this configuration."])
    heading, shown = _listing(result, limit, top)
    table = scheme_table(shown, {"conditioning": [f"{result.conditioning[s]:.3e}"
                                                  for s in shown]})
    more = left_out_line(len(result.balanced) - len(shown), "balanced schemes",
                         "--all lists every one, --json gives them as data")
    return "\n".join([*lines, "", heading, table, *more])


def gap_json(result: SchemeEnumeration) -> dict[str, Any] | None:
    """The enumeration's decision gap for JSON (None without one)."""
    gap = result.gap
    if gap is None:
        return None
    return {"largest_singular": gap.largest_singular, "smallest_regular": gap.smallest_regular,
            "ratio": json_number(gap.ratio), "sensitive": gap.sensitive}



def enumeration_json(mechanism: Mechanism, result: SchemeEnumeration) -> dict[str, Any]:
    """``schemes --json``: the counts, the decision gap, every balanced scheme and candidate."""

    def as_json(s: InputScheme) -> dict[str, Any]:
        return scheme_json(s, mechanism, conditioning=result.conditioning[s])

    return {
        "mechanism": mechanism.name,
        "q": np.asarray(result.configuration).tolist(),
        "joint_units": list(mechanism.joint_units),
        "n_subsets": result.n_subsets,
        "valid_count": result.valid_count,
        "per_limb": list(result.per_limb),
        "min_score": result.min_score,
        "decision_gap": gap_json(result),
        "balanced": [as_json(s) for s in result.balanced],
        "candidates": [as_json(s) for s in result.candidates],
    }


def sensitivity_warning(result: SchemeEnumeration) -> str | None:
    """The warning that the counts depend on the tolerance (a near-singular pose), if they do."""
    gap = result.gap
    if gap is None or not gap.sensitive:
        return None
    return (f"the counts are sensitive to the tolerance at this configuration: sets judged "
            f"singular reach a ratio of {gap.largest_singular:.2e} and regular ones go down to "
            f"{gap.smallest_regular:.2e}, a factor {gap.ratio:.3g} apart (under "
            f"{SENSITIVE_GAP:g}); the pose is near a singular one")


def ranked_text(mechanism: Mechanism, ranked: RankedSchemes,
                count: SchemeCountEstimate) -> str:
    """What ``schemes`` prints where the enumeration is too large: the best by matroid search."""
    split = "every split" if ranked.per_limb is None else split_text(ranked.per_limb)
    lines = [f"{mechanism.name}: {mechanism.n_joints} joints, too many sets to enumerate "
             f"({count.population:,} balanced sets, {split} per limb); the best "
             f"{len(ranked.schemes)} found by matroid {ranked.method} "
             f"({ranked.parts_solved} parts solved)",
             f"valid balanced schemes: about {count.estimate:,.0f} ({count.confidence:.0%} "
             f"interval {count.low:,.0f} to {count.high:,.0f}, from {count.samples:,} random "
             "sets)", ""]
    conditioning = [f"{c:.3e}" for c in ranked.conditioning]
    return "\n".join(lines) + scheme_table(ranked.schemes, {"conditioning": conditioning})


def ranked_json(mechanism: Mechanism, ranked: RankedSchemes,
                count: SchemeCountEstimate) -> dict[str, Any]:
    """``schemes --json`` where the enumeration is too large: the best and the count's estimate."""
    return {
        "mechanism": mechanism.name, "q": np.asarray(ranked.configuration).tolist(),
        "joint_units": list(mechanism.joint_units), "method": ranked.method,
        "per_limb": None if ranked.per_limb is None else list(ranked.per_limb),
        "parts_solved": ranked.parts_solved,
        "count": {"population": count.population, "estimate": count.estimate,
                  "standard_error": count.standard_error, "low": count.low, "high": count.high,
                  "confidence": count.confidence, "samples": count.samples, "seed": count.seed},
        "best": [scheme_json(s, mechanism, conditioning=json_number(c))
                 for s, c in zip(ranked.schemes, ranked.conditioning, strict=True)],
    }
