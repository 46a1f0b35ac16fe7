"""The ``schemes`` workflow: the valid actuation schemes of a study's mechanism at a configuration.

The options left open take the study defaults: the reference configuration,
the split of a balanced scheme and the candidates' threshold. When the run is
the one a built-in's source published (its reference configuration and
split), the published counts come with it. Where the enumeration would
examine more than :data:`~dualarm_opt.schemes.enumeration.MAX_PASSIVE_SETS`
passive sets (six arms on one platform), the best balanced schemes are found
by matroid intersection instead and their count estimated from random sets.
"""

from __future__ import annotations

from dataclasses import dataclass

from dualarm_opt.app.study import Study
from dualarm_opt.configurations import schemes_configuration
from dualarm_opt.mechanism.builtins import PublishedCounts
from dualarm_opt.schemes import (
    MAX_PASSIVE_SETS,
    RankedSchemes,
    SchemeCountEstimate,
    SchemeEnumeration,
    best_by_score,
    enumerate_schemes,
    enumeration_size,
    estimate_scheme_count,
    mechanism_chain,
    per_limb_counts,
)

#: The best schemes ranked where the enumeration is too large, unless ``top`` says.
RANKED_AT_SCALE = 10


@dataclass(frozen=True)
class SchemesOptions:
    """What to enumerate; each None takes the study's default.

    Attributes
    ----------
    configuration
        A named configuration of the mechanism or a configuration file
        (default: the reference configuration).
    min_score
        The candidates' threshold on the score.
    per_limb
        Actuators per limb of a balanced scheme: one count for every limb, or
        one per limb.
    top
        How many best schemes to rank where the enumeration is too large
        (default :data:`RANKED_AT_SCALE`).
    """

    configuration: str | None = None
    min_score: int | None = None
    per_limb: int | tuple[int, ...] | None = None
    top: int | None = None


@dataclass(frozen=True)
class SchemesRun:
    """The enumeration, and what the mechanism's source publishes for it.

    Attributes
    ----------
    enumeration
        Every valid scheme, the balanced ones and the candidates; None where
        too many sets would be examined.
    published
        A built-in's published counts when the run is the published one
        (its reference configuration and split), else None.
    ranked
        Where there is no enumeration: the best balanced schemes.
    count
        Where there is no enumeration: the balanced schemes' estimated count.
    """

    enumeration: SchemeEnumeration | None
    published: PublishedCounts | None
    ranked: RankedSchemes | None = None
    count: SchemeCountEstimate | None = None


def run_schemes(study: Study, options: SchemesOptions) -> SchemesRun:
    """Enumerate the schemes of ``study`` at the configuration ``options`` names.

    The configuration must close the chain unless it is one of the
    mechanism's own named poses besides ``home``
    (:func:`~dualarm_opt.configurations.schemes_configuration`).
    """
    defaults = study.defaults
    q = schemes_configuration(study.mechanism, options.configuration, defaults)
    per_limb = defaults.per_limb if options.per_limb is None else options.per_limb
    chain = mechanism_chain(study.mechanism, q)
    limbs = len(chain.limbs)
    split = per_limb if per_limb is not None else (
        chain.mobility // limbs if chain.mobility % limbs == 0 else None)  # else refused below
    counts = None if split is None else per_limb_counts(split, chain)
    if counts is not None and enumeration_size(chain, counts) > MAX_PASSIVE_SETS:
        ranked = best_by_score(study.mechanism, q, k=options.top or RANKED_AT_SCALE,
                               per_limb=counts)
        count = estimate_scheme_count(study.mechanism, q, per_limb=counts)
        return SchemesRun(None, None, ranked, count)
    enumeration = enumerate_schemes(
        study.mechanism, q, per_limb=per_limb,
        min_score=defaults.min_score if options.min_score is None else options.min_score)
    published = (options.configuration in (None, defaults.reference_configuration)
                 and options.per_limb is None)
    return SchemesRun(enumeration, study.published if published else None)
