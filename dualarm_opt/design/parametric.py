"""A mechanism whose numeric parameters are CasADi symbols: limb bases, grasps, joint origins.

A design study changes some of a mechanism's numeric parameters
(:func:`~dualarm_opt.mechanism.parameters.mechanism_parameters`: the paper's
lengths, the limb base and grasp positions of a mechanism file, ...). The
mechanisms are built by plain Python builders, so the symbolic form is found
by probing them rather than by rewriting each builder: the mechanism is built
at the middle of the bounds and once more per parameter at its upper bound,
which gives every translation (base, grasp, joint origin) and joint limit as
an affine function of the parameters. The probe then builds the mechanism at
two more points of the box (its lower corner and an interior point) and
requires the affine form to reproduce them to round-off; the joints' kinds,
axes, mimics and every rotation must not change. Lengths and positions enter
every built-in and mechanism file this way, so the symbolic chain is exact,
not a linearisation; a parameter that turns a frame (the Stewart platform's
radii and height turn its legs' frames) is refused with an error naming it.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import casadi as ca
import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.checks import is_real
from dualarm_opt.exceptions import DualArmOptError, InvalidParameterError
from dualarm_opt.mechanism import Mechanism
from dualarm_opt.mechanism.limb import LimbPlacement
from dualarm_opt.mechanism.parameters import build_mechanism, mechanism_parameters

#: Relative tolerance of the affine check: a translation [mm] or limit rebuilt by the affine
#: form must match the builder to this times (1 + its magnitude).
AFFINE_RTOL = 1e-9


class DesignParameterError(DualArmOptError, ValueError):
    """A design parameter is unknown, badly bounded, or does not enter the kinematics affinely."""


@dataclass(frozen=True)
class _Geometry:
    """Every number of a mechanism that a design parameter may move, and what must stay."""

    translations: FloatArray  # (n_t, 3): per limb its base, its grasp, each joint origin [mm]
    rotations: FloatArray  # (n_t, 3, 3), the same frames' rotations
    limits: FloatArray  # (2, n_joints): lower and upper limits [rad] or [mm]
    structure: tuple[Any, ...]  # names, kinds, axes and mimics of every joint


def _geometry(mechanism: Mechanism) -> _Geometry:
    frames = []
    structure: list[Any] = []
    for limb in mechanism.limbs:
        frames += [limb.base, limb.grasp, *(j.origin for j in limb.joints)]
        structure.append((limb.name, tuple((j.name, j.kind, tuple(j.axis), j.mimic)
                                           for j in limb.joints)))
    stack = np.array(frames)
    limits = np.array([mechanism.lower_limits, mechanism.upper_limits])
    return _Geometry(stack[:, :3, 3], stack[:, :3, :3], limits, tuple(structure))


class ParametricMechanism:
    """A mechanism with some numeric parameters as symbols, the others at their defaults.

    Parameters
    ----------
    spec
        A built-in mechanism's name or a mechanism file (``FILE.toml``).
    bounds
        Per design parameter, its ``(lower, upper)`` bounds, in the
        parameter's own unit (mm for ``*_mm``).

    Raises
    ------
    ~dualarm_opt.design.parametric.DesignParameterError
        A name the mechanism does not have, bounds that are not finite or
        not increasing, a mechanism that cannot be built inside the bounds,
        or a parameter that turns a frame or enters non-affinely.
    """

    def __init__(self, spec: str | Path, bounds: Mapping[str, tuple[float, float]]) -> None:
        self.spec = spec
        known = mechanism_parameters(spec)
        if not bounds:
            raise DesignParameterError("a design needs at least one parameter")
        for name, pair in bounds.items():
            _check_bounds(name, pair, known, spec)
        #: The design parameters' names, in the order of the decision vector.
        self.names: tuple[str, ...] = tuple(bounds)
        #: Lower and upper bounds of the parameters.
        self.lower = np.array([float(bounds[n][0]) for n in self.names])
        self.upper = np.array([float(bounds[n][1]) for n in self.names])
        #: The parameters' defaults (the mechanism as shipped).
        self.defaults = np.array([known[n] for n in self.names])
        self._middle = (self.lower + self.upper) / 2
        #: The mechanism at the middle of the bounds.
        self.reference = self.build(self._middle)
        self._base = _geometry(self.reference)
        self._slopes_t, self._slopes_limits = self._probe()
        self._check_affine(self.lower)
        self._check_affine(self._middle + 0.3 * (self.upper - self._middle)
                           * np.where(np.arange(len(self.names)) % 2, 1.0, -1.0))

    @property
    def n_parameters(self) -> int:
        """Number of design parameters."""
        return len(self.names)

    def values(self, p: FloatArray) -> dict[str, float]:
        """The design parameters by name."""
        return {n: float(v) for n, v in zip(self.names, np.ravel(p), strict=True)}

    def build(self, p: FloatArray) -> Mechanism:
        """The numeric mechanism at parameter values ``p`` (the design's order)."""
        values = self.values(p)
        try:
            return build_mechanism(self.spec, values)
        except InvalidParameterError as exc:
            shown = ", ".join(f"{n} = {v:g}" for n, v in values.items())
            raise DesignParameterError(f"mechanism {str(self.spec)!r} cannot be built at "
                                       f"{shown}: {exc}") from None

    def _probe(self) -> tuple[FloatArray, FloatArray]:
        """Slopes of every translation (n_p, n_t, 3) and limit (n_p, 2, n_joints) per unit."""
        slopes_t, slopes_l = [], []
        for i, name in enumerate(self.names):
            p = self._middle.copy()
            p[i] = self.upper[i]
            moved = _geometry(self.build(p))
            self._check_same_frames(moved, name)
            step = self.upper[i] - self._middle[i]
            slopes_t.append((moved.translations - self._base.translations) / step)
            slopes_l.append(_difference(moved.limits, self._base.limits) / step)
        return np.array(slopes_t), np.array(slopes_l)

    def _check_same_frames(self, moved: _Geometry, name: str) -> None:
        if moved.structure != self._base.structure:
            raise DesignParameterError(f"design parameter {name} changes the mechanism's joints "
                                       "(their number, kinds, axes or mimics)")
        if not np.allclose(moved.rotations, self._base.rotations, rtol=0, atol=1e-12):
            raise DesignParameterError(
                f"design parameter {name} turns a frame of mechanism {str(self.spec)!r} (a limb "
                "base, grasp or joint origin); a design moves frames, it does not turn them")

    def _check_affine(self, p: FloatArray) -> None:
        """Raise unless the affine form reproduces the builder's mechanism at ``p``."""
        actual = _geometry(self.build(p))
        self._check_same_frames(actual, ", ".join(self.names))
        dp = p - self._middle
        translations = self._base.translations + np.tensordot(dp, self._slopes_t, axes=1)
        limits = self._base.limits + np.tensordot(dp, self._slopes_limits, axes=1)
        for label, predicted, built in (("positions", translations, actual.translations),
                                        ("joint limits", limits, actual.limits)):
            finite = np.isfinite(built)
            if not (np.array_equal(finite, np.isfinite(predicted)) and np.all(
                    np.abs(predicted[finite] - built[finite])
                    <= AFFINE_RTOL * (1 + np.abs(built[finite])))):
                raise DesignParameterError(
                    f"the {label} of mechanism {str(self.spec)!r} do not depend affinely on the "
                    f"design parameters {', '.join(self.names)}; a design supports parameters "
                    "that move limb bases, grasps and joint origins along straight lines")

    def _translations(self, p: ca.SX) -> list[ca.SX]:
        """Every frame's translation (3, 1) as an affine function of ``p``."""
        dp = p - ca.DM(self._middle)
        out = []
        for k in range(self._base.translations.shape[0]):
            value = ca.SX(ca.DM(self._base.translations[k]))
            for i in range(self.n_parameters):
                slope = self._slopes_t[i, k]
                if np.any(slope != 0):
                    value = value + ca.DM(slope) * dp[i]
            out.append(value)
        return out

    def placements(self, p: ca.SX) -> list[tuple[LimbPlacement, ca.SX]]:
        """Per limb, its symbolic placement and its grasp position (3, 1) in the platform [mm]."""
        frames = self._translations(p)
        out, k = [], 0
        for limb in self.reference.limbs:
            n = len(limb.joints)
            out.append((LimbPlacement(frames[k], tuple(frames[k + 2 : k + 2 + n])),
                        frames[k + 1]))
            k += 2 + n
        return out

    def limits(self, p: ca.SX) -> tuple[ca.SX, ca.SX]:
        """The joint limits (n_joints, 1) as affine functions of ``p`` [rad] or [mm].

        Infinite limits (a continuous joint) stay infinite.
        """
        dp = ca.vertcat(*[p[i] - self._middle[i] for i in range(self.n_parameters)])
        bounds = []
        for side in range(2):
            base = self._base.limits[side]
            slopes = np.nan_to_num(self._slopes_limits[:, side, :].T)  # (n_joints, n_p)
            bounds.append(ca.DM(base) + ca.DM(slopes) @ dp)
        return bounds[0], bounds[1]

    @property
    def moving_limits(self) -> np.ndarray[Any, np.dtype[np.bool_]]:
        """Per joint, whether a design parameter moves its limits."""
        moving: np.ndarray[Any, np.dtype[np.bool_]] = np.any(
            np.nan_to_num(self._slopes_limits) != 0, axis=(0, 1))
        return moving

    def limit_box(self) -> tuple[FloatArray, FloatArray]:
        """The loosest joint limits over the parameter box [rad] or [mm]."""
        low, high = self.lower - self._middle, self.upper - self._middle
        slopes = np.nan_to_num(self._slopes_limits)  # (n_p, 2, n_joints)
        reach_low = np.minimum(slopes * low[:, None, None], slopes * high[:, None, None]).sum(0)
        reach_high = np.maximum(slopes * low[:, None, None], slopes * high[:, None, None]).sum(0)
        return self._base.limits[0] + reach_low[0], self._base.limits[1] + reach_high[1]


def _difference(a: FloatArray, b: FloatArray) -> FloatArray:
    """``a - b`` with equal infinities giving 0 (a continuous joint's limits)."""
    out = np.zeros_like(a)
    finite = np.isfinite(a) & np.isfinite(b)
    out[finite] = a[finite] - b[finite]
    out[~finite & (a != b)] = np.nan
    return out


def _check_bounds(name: str, pair: object, known: Mapping[str, float],
                  spec: str | Path) -> None:
    if name not in known:
        raise DesignParameterError(f"mechanism {str(spec)!r} has no parameter {name!r}; its "
                                   f"parameters: {', '.join(known)}")
    ok = (isinstance(pair, tuple | list) and len(pair) == 2
          and all(is_real(v) and np.isfinite(v) for v in pair))
    if not ok:
        raise DesignParameterError(f"design parameter {name}: bounds must be two finite numbers "
                                   f"(lower, upper), got {pair!r}")
    lower, upper = (float(v) for v in pair)  # type: ignore[attr-defined]
    if not lower < upper:
        raise DesignParameterError(f"design parameter {name}: lower bound {lower:g} must be below "
                                   f"the upper bound {upper:g}")
