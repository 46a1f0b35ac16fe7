"""The rad/mm twist scaling: where a joint's unit and the characteristic length meet.

A joint's twist column ``(omega; v)`` is ``(rad/rad; mm/rad)`` for a revolute
joint and ``(rad/mm; mm/mm)`` for a prismatic one. With a characteristic
length L [mm] both become dimensionless: the linear rows are divided by L
and a prismatic joint's variable is counted in units of L, so a revolute
column becomes ``(omega; v / L)`` and a prismatic one ``(L omega; v)``, for a
pure translation ``(0; d)`` with ``d`` its unit direction. Rotations and
translations then compare on one scale, and nothing depends on the unit of
length. The same scaling with L = 1000 mm turns twists in mm into twists in
m (SI units).

Every twist, loop-closure matrix and pose Jacobian of the library is scaled
by :meth:`TwistScaling.scale`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray

_SYMBOLIC = (ca.SX, ca.MX, ca.DM)


@dataclass(frozen=True)
class TwistScaling:
    """The scaling of twist columns by a characteristic length (module docstring).

    Attributes
    ----------
    length_mm
        The characteristic length L [mm]: a float, or a CasADi expression
        (the design NLP's, which depends on the design).
    units
        Per joint column, the unit its variable is counted in: L for a
        prismatic joint, 1 for a revolute one. A float array (with any
        leading axes, for example one row per scheme) for a numeric length,
        else a CasADi column.
    """

    length_mm: Any
    units: Any

    def scale(self, twists: Any) -> Any:
        """Twist columns (..., 6 k, n), every block of six rows ``(omega; v)`` scaled.

        A numpy array gives a new array (``units`` broadcast over the
        leading axes); a CasADi matrix (6 k x n) gives an expression.
        """
        if isinstance(twists, _SYMBOLIC):
            return self._scaled_expression(twists)
        t = np.asarray(twists, dtype=float)
        blocks = t.reshape(*t.shape[:-2], t.shape[-2] // 6, 6, t.shape[-1])
        divided = np.concatenate([blocks[..., :3, :], blocks[..., 3:, :] / self.length_mm],
                                 axis=-2)
        units = np.asarray(self.units)[..., None, None, :]
        return np.asarray((divided * units).reshape(t.shape))

    def _scaled_expression(self, twists: Any) -> Any:
        """:meth:`scale` of a CasADi matrix (6 k x n)."""
        units: Any = self.units if isinstance(self.units, _SYMBOLIC) else ca.DM(self.units)
        diagonal: Any = ca.diag(units)
        blocks: list[Any] = []
        for top in range(0, twists.size1(), 6):
            blocks += [twists[top:top + 3, :] @ diagonal,
                       (twists[top + 3:top + 6, :] / self.length_mm) @ diagonal]
        return ca.vertcat(*blocks)


def twist_scaling(length_mm: Any, prismatic: ArrayLike) -> TwistScaling:
    """The scaling of twist columns by the length ``length_mm`` [mm] (module docstring).

    ``prismatic``: per joint column, whether the joint is prismatic (with
    any leading axes, for a numeric length).

    Examples
    --------
    >>> scaling = twist_scaling(1000.0, [False, True])
    >>> scaling.units
    array([   1., 1000.])
    >>> scaling.scale([[0, 0], [0, 0], [1, 0], [500, 0], [0, 0], [0, 1]])[:, 0]
    array([0. , 0. , 1. , 0.5, 0. , 0. ])
    """
    flags = np.asarray(prismatic, dtype=bool)
    if isinstance(length_mm, _SYMBOLIC):
        columns: list[Any] = [length_mm if p else 1.0 for p in flags]
        return TwistScaling(length_mm, ca.vertcat(*columns))
    units: FloatArray = np.where(flags, float(length_mm), 1.0)
    return TwistScaling(float(length_mm), units)
