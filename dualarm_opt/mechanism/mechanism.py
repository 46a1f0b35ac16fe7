"""A closed-chain mechanism: a 6-DoF platform held by k >= 2 serial limbs, built once in CasADi.

From the limbs' data alone the mechanism builds, symbolically: every limb's
tip pose in the world frame, the joint twists in the world frame derived by
differentiating those poses (a mimic joint contributes through the chain
rule, so a parallelogram comes out as a pure translation), and their
vectorised forms. The joint vector holds every limb's independent joints, limb
after limb; schemes number them from 1 across the whole mechanism.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from functools import cached_property
from itertools import pairwise
from pathlib import Path
from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray, as_array
from dualarm_opt.exceptions import InputFileError, InvalidParameterError, UnknownNameError
from dualarm_opt.files import number_array, read_json
from dualarm_opt.kinematics import MappedFunctions, angular_jacobian, rows
from dualarm_opt.mechanism.closure import Closure
from dualarm_opt.mechanism.limb import Limb

#: Most limbs a mechanism may have. The loop-closure matrix has 6 (k - 1) rows for k limbs
#: and every enumeration, check and statics evaluation works on it, so a runaway file
#: (thousands of limbs) would exhaust the memory there; 16 is far above the built-ins
#: (2 and 6) and the platforms in the literature (cable robots with 8 cables, hexapods).
#: Checked before any symbolic work.
MAX_LIMBS = 16


class Mechanism:
    """A platform held by serial limbs, with its symbolic kinematics compiled once.

    How a study of it runs by default is no part of the model
    (:class:`~dualarm_opt.mechanism.study_defaults.StudyDefaults`).

    Parameters
    ----------
    name
        Mechanism name.
    limbs
        At least two limbs with distinct names.
    configurations
        Named configurations besides ``"home"``, each with every independent
        joint [rad] or [mm].
    platform_home
        The platform's pose at home, (4, 4) [mm] in the world frame, if
        known (a mechanism file's ``[platform]`` table); data only: a home
        configuration reaching it is found above this package
        (:func:`~dualarm_opt.home.search.find_home`).
    limb_homes_given
        Whether every limb's home values were given (False: they are the
        middle of the limits, and with ``platform_home`` a home can be found).
    """

    def __init__(
        self,
        name: str,
        limbs: Sequence[Limb],
        *,
        configurations: Mapping[str, ArrayLike] | None = None,
        platform_home: ArrayLike | None = None,
        limb_homes_given: bool = True,
    ) -> None:
        self.name = name
        self.platform_home = _platform_home(platform_home, name)
        self.limb_homes_given = bool(limb_homes_given)
        self.limbs = tuple(limbs)
        if not 2 <= len(self.limbs) <= MAX_LIMBS:
            raise InvalidParameterError(f"mechanism {name!r}: a closed chain needs at least "
                                        f"two limbs and at most {MAX_LIMBS} (MAX_LIMBS), got "
                                        f"{len(self.limbs)}")
        names = [limb.name for limb in self.limbs]
        if len(set(names)) != len(names):
            raise InvalidParameterError(f"mechanism {name!r}: a limb name appears twice")
        self._build()
        self.configurations = {"home": self.home_configuration}
        for key, q in (configurations or {}).items():
            self.configurations[key] = self.check_configuration(q, f"configuration {key!r}")

    def _data(self) -> dict[str, Any]:
        """Every keyword argument this mechanism was built with (its limbs aside)."""
        return {"configurations": {k: v for k, v in self.configurations.items() if k != "home"},
                "platform_home": self.platform_home, "limb_homes_given": self.limb_homes_given}

    def with_limbs(self, limbs: Sequence[Limb], **changes: Any) -> Mechanism:
        """The same mechanism with other limbs (moved, other homes), every other datum kept.

        ``changes`` override keyword arguments of the constructor.
        """
        return Mechanism(self.name, limbs, **{**self._data(), **changes})

    def __reduce__(self) -> tuple[Any, tuple[Any, ...]]:
        """Pickle the data only; the CasADi functions are rebuilt (for worker processes)."""
        return (_rebuild, (self.name, self.limbs, self._data()))

    # ------------------------------------------------------------- layout
    @property
    def limb_sizes(self) -> tuple[int, ...]:
        """Independent joints of each limb."""
        return tuple(limb.n_independent for limb in self.limbs)

    @property
    def n_joints(self) -> int:
        """Independent joints of the whole mechanism."""
        return sum(self.limb_sizes)

    @property
    def limb_slices(self) -> tuple[slice, ...]:
        """Where each limb's joints sit in the mechanism's joint vector."""
        starts = np.cumsum((0, *self.limb_sizes))
        return tuple(slice(int(a), int(b)) for a, b in pairwise(starts))

    @property
    def lower_limits(self) -> FloatArray:
        """Lower limits of every independent joint [rad, or mm for a prismatic joint]."""
        return np.concatenate([limb.lower_limits for limb in self.limbs])

    @property
    def upper_limits(self) -> FloatArray:
        """Upper limits of every independent joint [rad, or mm for a prismatic joint]."""
        return np.concatenate([limb.upper_limits for limb in self.limbs])

    @property
    def prismatic(self) -> np.ndarray[Any, np.dtype[np.bool_]]:
        """Per independent joint of the mechanism, whether it is prismatic."""
        return np.concatenate([limb.prismatic for limb in self.limbs])

    @property
    def joint_units(self) -> tuple[str, ...]:
        """Per independent joint of the mechanism, the unit of its value: ``"rad"`` or ``"mm"``."""
        return tuple(unit for limb in self.limbs for unit in limb.joint_units)

    @property
    def home_configuration(self) -> FloatArray:
        """Every limb's home values, limb after limb [rad] or [mm]."""
        return np.concatenate([np.asarray(limb.home) for limb in self.limbs])

    @property
    def joint_scores(self) -> tuple[int, ...]:
        """Base-proximity score of every independent joint."""
        return tuple(s for limb in self.limbs for s in (limb.scores or ()))

    @cached_property
    def closure(self) -> Closure:
        """Its limbs' loop-closure constraints (:class:`~dualarm_opt.mechanism.closure.Closure`)."""
        return Closure(self)

    @cached_property
    def characteristic_length_mm(self) -> float:
        """Length that scales linear twist parts for rank tests: the longest limb's reach [mm]."""
        return max(limb.reach_mm for limb in self.limbs)

    # -------------------------------------------------------------- build
    def _build(self) -> None:
        q = ca.SX.sym("q", self.n_joints)
        outputs, twists = [], []
        for limb, cols in zip(self.limbs, self.limb_slices, strict=True):
            p, r = limb.tip_pose(q[cols])
            outputs += [p, rows(r)]
            angular = angular_jacobian(r, q[cols])
            d_position = ca.jacobian(p, q[cols])
            for j in range(limb.n_independent):
                omega = angular[:, j]
                twists.append(ca.vertcat(omega, d_position[:, j] - ca.cross(omega, p)))
        #: Every limb's tip pose in the world: q -> p_1, R_1 (9, row by row), p_2, ...
        self.tip_poses_function = ca.Function("tip_poses", [q], outputs)
        #: Joint twists (omega; v) about the world origin: q -> 6 x n_joints.
        self.twists_function = ca.Function("twists", [q], [ca.horzcat(*twists)])
        #: Mapped forms of the functions, built once per size.
        self.mapped = MappedFunctions()
        self._points_function: ca.Function | None = None

    # ------------------------------------------------------------ numeric
    def check_configuration(self, q: ArrayLike, name: str = "q") -> FloatArray:
        """Validate every independent joint's value and return them as an array."""
        return as_array(q, (self.n_joints,), name)

    def tip_poses(self, q: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Every limb's tip position (k, 3) [mm] and rotation (k, 3, 3) in the world frame."""
        out = self.tip_poses_function(self.check_configuration(q))
        positions = np.array([np.asarray(p).ravel() for p in out[::2]])
        rotations = np.array([np.asarray(r).reshape(3, 3) for r in out[1::2]])
        return positions, rotations

    def twists(self, q: ArrayLike) -> FloatArray:
        """Joint twists (omega; v) in the world frame about its origin, shape (6, n_joints)."""
        return np.asarray(self.twists_function(self.check_configuration(q)))

    def twists_many(self, q: ArrayLike) -> FloatArray:
        """Vectorised :meth:`twists`: shape (m, n_joints) in, (m, 6, n_joints) out."""
        qs = as_array(q, (-1, self.n_joints), "q")
        out = np.asarray(self.mapped(self.twists_function, qs.shape[0])(qs.T))
        return np.ascontiguousarray(out.reshape(6, qs.shape[0], self.n_joints).transpose(1, 0, 2))

    def tool_targets(
        self, centres_mm: ArrayLike, rotations: ArrayLike
    ) -> tuple[FloatArray, FloatArray]:
        """Per-limb tip targets in the world frame from platform poses.

        Parameters
        ----------
        centres_mm
            Platform positions, shape (n, 3) [mm].
        rotations
            Platform rotations, shape (n, 3, 3).

        Returns
        -------
        positions, rotations
            Shapes (n, k, 3) [mm] and (n, k, 3, 3): platform pose times each
            limb's grasp.
        """
        c = as_array(centres_mm, (-1, 3), "centres_mm")
        r = as_array(rotations, (c.shape[0], 3, 3), "rotations")
        grasps = np.stack([limb.grasp for limb in self.limbs])
        positions = c[:, None] + np.einsum("nij,kj->nki", r, grasps[:, :3, 3])
        tips = np.einsum("nij,kjl->nkil", r, grasps[:, :3, :3])
        return positions, tips

    def limb_targets(
        self, centres_mm: ArrayLike, rotations: ArrayLike
    ) -> tuple[FloatArray, FloatArray]:
        """Per-limb tip targets in each limb's base frame, for the IK solvers.

        The targets of :meth:`tool_targets` expressed in each limb's base frame
        (``base^-1`` times the world pose): shapes (n, k, 3) [mm] and
        (n, k, 3, 3).
        """
        positions, tips = self.tool_targets(centres_mm, rotations)
        bases = np.stack([limb.base for limb in self.limbs])
        base_r = np.swapaxes(bases[:, :3, :3], 1, 2)  # R_b^T per limb
        local_p = np.einsum("kij,nkj->nki", base_r, positions - bases[None, :, :3, 3])
        local_r = np.einsum("kij,nkjl->nkil", base_r, tips)
        return local_p, local_r

    def joint_points(self, q: ArrayLike) -> list[FloatArray]:
        """Per limb, the base link's origin and every joint's child-link origin [mm], world frame.

        For drawing: limb ``i`` gives an array (joints of the limb + 1, 3);
        consecutive points coincide where a joint has no offset.
        """
        if self._points_function is None:
            sym = ca.SX.sym("q", self.n_joints)
            origins = [ca.horzcat(*[f[:3, 3] for f in limb.frames(sym[cols])]).T
                       for limb, cols in zip(self.limbs, self.limb_slices, strict=True)]
            self._points_function = ca.Function("joint_points", [sym], origins)
        out = self._points_function(self.check_configuration(q))
        return [np.asarray(points) for points in (out if isinstance(out, tuple | list) else [out])]

    def platform_poses(self, q: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """The platform pose each limb implies at many configurations (tip pose times grasp^-1).

        Parameters
        ----------
        q
            Configurations, shape (m, n_joints).

        Returns
        -------
        centres, rotations
            Shapes (m, k, 3) [mm] and (m, k, 3, 3).
        """
        qs = as_array(q, (-1, self.n_joints), "q")
        out = self.mapped(self.tip_poses_function, qs.shape[0])(qs.T)
        tips_p = np.stack([np.asarray(p).T for p in out[::2]], axis=1)
        tips_r = np.stack([np.asarray(r).T.reshape(-1, 3, 3) for r in out[1::2]], axis=1)
        grasps = np.stack([limb.grasp for limb in self.limbs])
        rotations = tips_r @ np.swapaxes(grasps[:, :3, :3], 1, 2)
        centres = tips_p - np.einsum("mkij,kj->mki", rotations, grasps[:, :3, 3])
        return centres, rotations

    def configuration(self, name: str) -> FloatArray:
        """A named configuration (``"home"`` and the mechanism's own)."""
        if name not in self.configurations:
            raise UnknownNameError("configuration", name, self.configurations)
        return self.configurations[name]

    def load_configuration(self, path: str | Path) -> FloatArray:
        """Read a configuration file of this mechanism [rad] or [mm].

        JSON ``{"q": [...]}`` with every independent joint in limb order, or
        ``{"limbs": {"NAME": [...], ...}}`` with each limb's joints.
        """
        data = read_json(path, "configuration")
        if isinstance(data, dict) and "q" in data and "limbs" in data:
            raise InputFileError(f"{path}: give 'q' or 'limbs', not both")
        if isinstance(data, dict) and "q" in data:
            q = number_array(data["q"], f"'q' in {path}", 1)
            return as_array(q, (self.n_joints,), f"'q' in {path}")
        if isinstance(data, dict) and isinstance(data.get("limbs"), dict):
            given = data["limbs"]
            missing = [limb.name for limb in self.limbs if limb.name not in given]
            extra = sorted(set(given) - {limb.name for limb in self.limbs})
            if missing or extra:
                raise InputFileError(f"'limbs' in {path} needs exactly the limbs "
                                     f"{', '.join(limb.name for limb in self.limbs)}")
            parts = [as_array(number_array(given[limb.name], f"'{limb.name}' in {path}", 1),
                              (limb.n_independent,), f"'{limb.name}' in {path}")
                     for limb in self.limbs]
            return np.concatenate(parts)
        raise InputFileError(f"configuration file {path} needs a key 'q' with "
                             f"{self.n_joints} values or a key 'limbs'")


def _rebuild(name: str, limbs: Sequence[Limb], data: Mapping[str, Any]) -> Mechanism:
    return Mechanism(name, limbs, **data)


def _platform_home(pose: ArrayLike | None, name: str) -> FloatArray | None:
    """A platform home pose as a finite rigid (4, 4) transform [mm], or None."""
    if pose is None:
        return None
    matrix = np.array(pose, dtype=float)
    ok = (matrix.shape == (4, 4) and bool(np.all(np.isfinite(matrix)))
          and np.allclose(matrix[3], (0.0, 0.0, 0.0, 1.0))
          and np.allclose(matrix[:3, :3] @ matrix[:3, :3].T, np.eye(3), atol=1e-9)
          and np.linalg.det(matrix[:3, :3]) > 0)
    if not ok:
        raise InvalidParameterError(f"mechanism {name!r}: platform_home must be a finite rigid "
                                    "4 x 4 transform")
    matrix.setflags(write=False)
    return matrix


def check_mechanism(value: object, name: str = "mechanism") -> Mechanism:
    """``value`` if it is a :class:`.Mechanism`, else an error naming ``name`` and the type.

    A name or a file path is not a mechanism: :func:`.get_mechanism`
    builds one from it, and the error says so.
    """
    if not isinstance(value, Mechanism):
        hint = (f" ({value!r} is a name or file: get_mechanism({value!r}) builds it)"
                if isinstance(value, str | Path) else "")
        raise InvalidParameterError(f"{name} must be a Mechanism, got "
                                    f"{type(value).__name__}{hint}")
    return value
