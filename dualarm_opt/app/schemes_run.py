"""The ``schemes`` workflow: the valid actuation schemes of a study's mechanism at a configuration.

The options left open take the study defaults: the reference configuration,
the split of a balanced scheme and the candidates' threshold. When the run is
the one a built-in's source published (its reference configuration and
split), the published counts come with it.
"""

from __future__ import annotations

from dataclasses import dataclass

from dualarm_opt.app.study import Study
from dualarm_opt.configurations import schemes_configuration
from dualarm_opt.mechanism.builtins import PublishedCounts
from dualarm_opt.schemes import SchemeEnumeration, enumerate_schemes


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
    """

    configuration: str | None = None
    min_score: int | None = None
    per_limb: int | tuple[int, ...] | None = None


@dataclass(frozen=True)
class SchemesRun:
    """The enumeration, and what the mechanism's source publishes for it.

    Attributes
    ----------
    enumeration
        Every valid scheme, the balanced ones and the candidates.
    published
        A built-in's published counts when the run is the published one
        (its reference configuration and split), else None.
    """

    enumeration: SchemeEnumeration
    published: PublishedCounts | None


def run_schemes(study: Study, options: SchemesOptions) -> SchemesRun:
    """Enumerate the schemes of ``study`` at the configuration ``options`` names.

    The configuration must close the chain unless it is one of the
    mechanism's own named poses besides ``home``
    (:func:`~dualarm_opt.configurations.schemes_configuration`).
    """
    defaults = study.defaults
    q = schemes_configuration(study.mechanism, options.configuration, defaults)
    enumeration = enumerate_schemes(
        study.mechanism, q,
        per_limb=defaults.per_limb if options.per_limb is None else options.per_limb,
        min_score=defaults.min_score if options.min_score is None else options.min_score)
    published = (options.configuration in (None, defaults.reference_configuration)
                 and options.per_limb is None)
    return SchemesRun(enumeration, study.published if published else None)
