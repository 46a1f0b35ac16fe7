"""The paper's dual-arm robot as a mechanism described by data.

Each arm is a chain of URDF-like joints: the base revolute t1 about Z; three
parallelograms, each a revolute about -Y by its absolute angle t2, t3 or t4,
a long side l1 along X, and a mimic joint with multiplier -1 that turns the
link back, so the distal link keeps its orientation; the radial offset m;
and the Z-Y-Z wrist t5, t6 (about -Y), t7. In closed form (``docs/model.md``;
the tests keep this closed form as the independent reference)::

    p = (r cos t1, r sin t1, h),  r = l1 (cos t2 + cos t3 + cos t4) + m,
    h = l1 (sin t2 + sin t3 + sin t4),  R = Rz(t1 + t5) Ry(-t6) Rz(t7)

with arm i's base at A_i = (0, +-l3, 0) and its grasp point at B_i = C +
R_C (0, +-l2, 0), tool rotation R_C R_G. Units: mm, rad.

The paper gives no masses; the arm carries a stated mass model
(:func:`paper_arm_inertias`, ``docs/model.md``): square aluminium tubes for
the parallelograms' long sides and the radial offset, point masses for the
wrist.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from dualarm_opt.arrays import FloatArray, as_rotations
from dualarm_opt.checks import is_real
from dualarm_opt.exceptions import InvalidInputError, InvalidParameterError
from dualarm_opt.mechanism.inertia import LinkInertia
from dualarm_opt.mechanism.joint import Joint, Mimic, transform_from
from dualarm_opt.mechanism.limb import Limb
from dualarm_opt.mechanism.mechanism import Mechanism
from dualarm_opt.mechanism.study_defaults import StudyDefaults
from dualarm_opt.rotations import rot_y, rot_z
from dualarm_opt.units import MM_PER_M

#: Independent joints of one arm of the paper's robot.
PAPER_ARM_JOINTS = 7
#: Base-proximity score of each joint of one arm (paper 2.1.3).
PAPER_JOINT_SCORES: tuple[int, ...] = (10, 8, 6, 4, 2, 2, 2)
#: Actuators per arm of a balanced scheme (paper principle 1).
PAPER_PER_ARM = 4
#: Candidates score at least this much (paper: 26 schemes >= 44).
PAPER_MIN_SCORE = 44
#: How the paper's study runs: 4 actuators per arm, candidates scoring >= 44 at the
#: initial configuration (eq. 1-2), the arc ``z0``, and the closed form ``analytic``
#: besides the generic solvers.
PAPER_DEFAULTS = StudyDefaults(per_limb=PAPER_PER_ARM, min_score=PAPER_MIN_SCORE,
                               trajectory="z0", reference_configuration="paper-initial",
                               solvers=("analytic",))

#: Joint limits of one arm, paper eq. (12) [rad].
PAPER_LOWER_LIMITS_RAD: tuple[float, ...] = (
    -np.pi / 2, 0.0, -2 * np.pi / 3, 0.0, -np.pi / 3, -np.pi, -np.pi / 2,
)
PAPER_UPPER_LIMITS_RAD: tuple[float, ...] = (
    np.pi / 2, 2 * np.pi / 3, 0.0, 2 * np.pi / 3, np.pi / 3, np.pi, np.pi / 3,
)

Z = np.array([0.0, 0.0, 1.0])
MINUS_Y = np.array([0.0, -1.0, 0.0])

# The mass model (the paper gives no masses; docs/model.md, deviation 10).
#: Density of the tubes: aluminium [kg/m^3].
PAPER_TUBE_DENSITY_KG_M3 = 2700.0
#: Outer side of the square tubes [mm].
PAPER_TUBE_SIDE_MM = 80.0
#: Wall thickness of the square tubes [mm].
PAPER_TUBE_WALL_MM = 4.0
#: Point masses of the wrist at its centre, on the links that t5, t6 and t7 turn [kg].
PAPER_WRIST_MASSES_KG: tuple[float, float, float] = (5.0, 3.0, 2.0)
#: Tubes per parallelogram counted on the link that t2, t3 or t4 turns: the driven long
#: side and the parallel one (see :func:`paper_arm_inertias`).
PAPER_TUBES_PER_PARALLELOGRAM = 2


def default_grasp_rotation() -> FloatArray:
    """Default grasp rotation R_G = Rz(20 deg) Ry(-90 deg) of the model (``docs/model.md``)."""
    return np.asarray(rot_z(np.deg2rad(20.0)) @ rot_y(np.deg2rad(-90.0)), dtype=float)


@dataclass(frozen=True)
class RobotParameters:
    """Geometric parameters and joint limits of the dual-arm robot.

    Attributes
    ----------
    l1_mm
        Long side of each parallelogram [mm].
    m_mm
        Radial offset of the grasp point [mm].
    l2_mm
        Distance from a grasp point to the platform centre [mm].
    l3_mm
        Half the distance between the two arm bases [mm].
    lower_limits_rad, upper_limits_rad
        Joint limits of one arm (7 values each) [rad].
    grasp_rotation
        Rotation R_G of the tool relative to the platform, as three rows.
    """

    l1_mm: float = 1200.0
    m_mm: float = 200.0
    l2_mm: float = 200.0
    l3_mm: float = 250.0
    lower_limits_rad: tuple[float, ...] = PAPER_LOWER_LIMITS_RAD
    upper_limits_rad: tuple[float, ...] = PAPER_UPPER_LIMITS_RAD
    grasp_rotation: tuple[tuple[float, ...], ...] = field(
        default_factory=lambda: tuple(map(tuple, default_grasp_rotation()))
    )

    def __post_init__(self) -> None:
        """Validate lengths, limits and the grasp rotation; store them as floats and tuples."""
        for name in ("l1_mm", "m_mm", "l2_mm", "l3_mm"):
            value = getattr(self, name)
            if not (is_real(value) and np.isfinite(value) and value > 0):
                raise InvalidParameterError(
                    f"{name} must be a finite positive length [mm], got {value!r}"
                )
            object.__setattr__(self, name, float(value))
        lower = _limits(self.lower_limits_rad, "lower_limits_rad")
        upper = _limits(self.upper_limits_rad, "upper_limits_rad")
        bad = np.flatnonzero(lower >= upper)
        if bad.size:
            j = int(bad[0])
            raise InvalidParameterError(
                f"joint {j + 1}: lower limit {lower[j]:.6g} rad must be below "
                f"upper limit {upper[j]:.6g} rad"
            )
        object.__setattr__(self, "lower_limits_rad", tuple(lower.tolist()))
        object.__setattr__(self, "upper_limits_rad", tuple(upper.tolist()))
        try:
            grasp = as_rotations(np.asarray(self.grasp_rotation, dtype=float)[None], 1,
                                 "grasp_rotation")[0]
        except (InvalidInputError, TypeError, ValueError) as exc:
            raise InvalidParameterError(f"grasp_rotation must be a rotation matrix: {exc}") from exc
        object.__setattr__(self, "grasp_rotation", tuple(map(tuple, grasp.tolist())))


def _limits(values: object, name: str) -> FloatArray:
    """One arm's joint limits as 7 finite floats [rad]."""
    items = list(values) if isinstance(values, Sequence | np.ndarray) else None
    if items is None or len(items) != PAPER_ARM_JOINTS or not all(map(is_real, items)):
        raise InvalidParameterError(
            f"{name} needs {PAPER_ARM_JOINTS} values (numbers [rad]), got {values!r}"
        )
    array = np.asarray(items, dtype=float)
    if not np.all(np.isfinite(array)):
        raise InvalidParameterError(f"{name} must be finite, got {values!r}")
    return array


def paper_initial_configuration(parallelogram_rad: float = np.pi / 6) -> FloatArray:
    """The paper's initial configuration (eq. 1-2) of both arms [rad], shape (14,).

    All parallelogram sides parallel (t2 = t3 = t4 = ``parallelogram_rad``)
    and the wrist axes along Z, X, Y (t5 = -pi/2, t6 = pi/2, t7 = 0). It is
    a configuration for the screw analysis; t3 > 0 lies outside the joint
    limits.
    """
    a = float(parallelogram_rad)
    return np.array([0.0, a, a, a, -np.pi / 2, np.pi / 2, 0.0] * 2)


def paper_home_configuration(parameters: RobotParameters) -> FloatArray:
    """Documented start configuration of one arm for trajectory IK [rad], shape (7,).

    t1 = 0, parallelogram (pi/4, -pi/6, pi/4), wrist at the default grasp
    rotation (t5 = 20 deg, t6 = 90 deg, t7 = 0), moved 1e-6 rad inside any
    limit it would cross. The default robot's grasp point is then at about
    (2936, 0, 1097) mm from its base.
    """
    q = np.array([0.0, np.pi / 4, -np.pi / 6, np.pi / 4, np.deg2rad(20.0), np.pi / 2, 0.0])
    lower = np.asarray(parameters.lower_limits_rad)
    upper = np.asarray(parameters.upper_limits_rad)
    return np.asarray(np.clip(q, lower + 1e-6, upper - 1e-6), dtype=float)


def _offset(x_mm: float) -> FloatArray:
    return transform_from(np.array([x_mm, 0.0, 0.0]), np.eye(3))


def square_tube(length_mm: float, count: int = 1) -> LinkInertia:
    """``count`` coincident square aluminium tubes along X from the link origin.

    Section :data:`PAPER_TUBE_SIDE_MM` outside, wall :data:`PAPER_TUBE_WALL_MM`,
    density :data:`PAPER_TUBE_DENSITY_KG_M3`; the mass is ``rho (b^2 - a^2) L``
    per tube (``b`` the outer side, ``a = b - 2 t`` the inner one), the centre
    of mass at ``(L / 2, 0, 0)``, and the tensor about it that of a uniform
    prism of that section: ``M (b^2 + a^2) / 6`` about the tube's axis and
    ``M L^2 / 12 + M (b^2 + a^2) / 12`` across it.
    """
    side = PAPER_TUBE_SIDE_MM / MM_PER_M
    inner = (PAPER_TUBE_SIDE_MM - 2 * PAPER_TUBE_WALL_MM) / MM_PER_M
    length = length_mm / MM_PER_M
    mass = count * PAPER_TUBE_DENSITY_KG_M3 * (side**2 - inner**2) * length
    section = side**2 + inner**2
    axial, across = mass * section / 6, mass * (length**2 + section) / 12
    return LinkInertia(mass, (length_mm / 2, 0.0, 0.0),
                       ((axial, 0.0, 0.0), (0.0, across, 0.0), (0.0, 0.0, across)))


def paper_arm_inertias(parameters: RobotParameters) -> dict[str, LinkInertia]:
    """The stated mass model of one arm: the inertial of each massive joint's child link.

    - ``t2``, ``t3``, ``t4``: the link each turns carries both long sides of
      its parallelogram, two tubes of length ``l1`` (:func:`square_tube`).
      The chain has one link per parallelogram side that turns: the parallel
      long side turns by the same angle but about a pivot a short side away,
      so the model counts it on the driven side's link as if the short sides
      had zero length (the paper gives none). The short sides and the
      translating distal link of each parallelogram (the link of
      ``t2_parallel`` ... ``t4_parallel``, whose orientation stays that of the
      link of ``t1``) are massless, save for the last:
    - ``t4_parallel``: its link holds the radial offset ``m`` up to the
      wrist, one tube of length ``m``.
    - ``t5``, ``t6``, ``t7``: point masses :data:`PAPER_WRIST_MASSES_KG` at
      the wrist centre (the origin of each of these links).

    The link of ``t1`` (the turntable) is massless. Masses in kg, centres of
    mass in the child link's frame in mm, tensors in kg m^2.
    """
    tubes = square_tube(parameters.l1_mm, PAPER_TUBES_PER_PARALLELOGRAM)
    wrist = dict(zip(("t5", "t6", "t7"), PAPER_WRIST_MASSES_KG, strict=True))
    return {"t2": tubes, "t3": tubes, "t4": tubes,
            "t4_parallel": square_tube(parameters.m_mm),
            **{name: LinkInertia.point(mass) for name, mass in wrist.items()}}


def paper_arm_joints(parameters: RobotParameters) -> tuple[Joint, ...]:
    """The joints of one arm of the paper's robot, from its base link to the grasp point.

    Each carries its child link's inertial of :func:`paper_arm_inertias`.
    """
    lo, hi = parameters.lower_limits_rad, parameters.upper_limits_rad
    l1, m = parameters.l1_mm, parameters.m_mm
    mass = paper_arm_inertias(parameters)
    joints = [Joint("t1", "revolute", np.eye(4), Z, lo[0], hi[0])]
    for k in (1, 2, 3):
        name = f"t{k + 1}"
        parallel = f"{name}_parallel"
        joints += [Joint(name, "revolute", np.eye(4), MINUS_Y, lo[k], hi[k],
                         inertia=mass.get(name)),
                   Joint(parallel, "revolute", _offset(l1), MINUS_Y, mimic=Mimic(name, -1.0),
                         inertia=mass.get(parallel))]
    joints += [Joint("t5", "revolute", _offset(m), Z, lo[4], hi[4], inertia=mass["t5"]),
               Joint("t6", "revolute", np.eye(4), MINUS_Y, lo[5], hi[5], inertia=mass["t6"]),
               Joint("t7", "revolute", np.eye(4), Z, lo[6], hi[6], inertia=mass["t7"])]
    return tuple(joints)


def paper_mechanism(parameters: RobotParameters | None = None) -> Mechanism:
    """The paper's closed chain (two 7-joint arms) as a :class:`.Mechanism`.

    Its named configurations are ``"home"`` (both arms at
    :func:`paper_home_configuration`) and ``"paper-initial"`` (eq. 1-2); its
    study's defaults are :data:`PAPER_DEFAULTS`.
    """
    if parameters is not None and not isinstance(parameters, RobotParameters):
        raise InvalidParameterError(
            f"parameters must be a RobotParameters, got {type(parameters).__name__} "
            f"{parameters!r}"
        )
    p = parameters if parameters is not None else RobotParameters()
    grasp_rotation = np.asarray(p.grasp_rotation, dtype=float)
    joints = paper_arm_joints(p)
    limbs = [
        Limb(f"arm{arm + 1}", joints,
             base=transform_from(np.array([0.0, side * p.l3_mm, 0.0]), np.eye(3)),
             grasp=transform_from(np.array([0.0, side * p.l2_mm, 0.0]), grasp_rotation),
             home=paper_home_configuration(p), scores=PAPER_JOINT_SCORES)
        for arm, side in enumerate((1.0, -1.0))
    ]
    return Mechanism("paper", limbs,
                     configurations={"paper-initial": paper_initial_configuration()})
