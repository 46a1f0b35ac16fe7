"""A Gough-Stewart 6-UPS platform as a mechanism: 6 limbs, 36 joints, mobility 6.

Each limb runs from a base point b_i to a platform point p_i: a universal
joint (two revolutes about the limb frame's X and Y), a prismatic leg along
its Z (the leg length, in mm) and a spherical joint (three revolutes about X,
Y, Z). The limb frame's Z points along the leg at the home pose, so the home
configuration (every angle 0, every leg at its home length) holds the
platform level at ``height_mm`` above the base centre. The geometry is the
classic 6-6 one: base points in pairs 20 deg apart around 0, 120 and 240 deg,
platform points in pairs 20 deg apart around 60, 180 and 300 deg, each leg
joining neighbouring points of the two hexagons.

Mass model (stated, for the dynamics): each leg is a cylinder on the
universal-joint side, 3 kg, and a rod on the prismatic side, 1.5 kg, both
uniform solid cylinders 400 mm long along the leg, of radius 40 mm and
15 mm. The cylinder rides on the link that ``u_y`` turns, its centre 200 mm
from the universal joint along the leg; the rod on the link the prismatic
joint moves, whose frame is at the spherical joint, its centre 200 mm from
it towards the base. The joint crosses and the platform are massless (what
the platform carries is the payload): 4.5 kg per leg, 27 kg in all.
"""

from __future__ import annotations

import inspect
from collections.abc import Mapping

import numpy as np

from dualarm_opt.mechanism.builtins.registry import BuiltinMechanism
from dualarm_opt.mechanism.inertia import LinkInertia
from dualarm_opt.mechanism.joint import Joint, transform_from
from dualarm_opt.mechanism.limb import Limb
from dualarm_opt.mechanism.mechanism import Mechanism
from dualarm_opt.mechanism.study_defaults import StudyDefaults
from dualarm_opt.units import MM_PER_M

#: Base and platform attachment angles of the six legs [deg].
BASE_ANGLES_DEG = (-10.0, 10.0, 110.0, 130.0, 230.0, 250.0)
PLATFORM_ANGLES_DEG = (-50.0, 50.0, 70.0, 170.0, 190.0, 290.0)
#: Joint range of the universal and spherical joints [rad].
ANGLE_LIMIT_RAD = np.pi / 3
AXES = np.eye(3)
#: The cylinder of each leg, on the link that the universal joint's ``u_y`` turns: its mass
#: [kg], length and radius [mm]; its centre lies half its length from the joint along the leg.
CYLINDER_MASS_KG = 3.0
CYLINDER_LENGTH_MM = 400.0
CYLINDER_RADIUS_MM = 40.0
#: The rod of each leg, on the link the prismatic joint moves (frame at the spherical joint):
#: its mass [kg], length and radius [mm]; its centre lies half its length from the spherical
#: joint towards the base.
ROD_MASS_KG = 1.5
ROD_LENGTH_MM = 400.0
ROD_RADIUS_MM = 15.0


def _leg_frame(direction: np.ndarray) -> np.ndarray:
    """A rotation whose Z axis is ``direction`` (unit)."""
    x = np.cross([0.0, 0.0, 1.0], direction)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(direction, x), direction])


def leg_cylinder(mass_kg: float, length_mm: float, radius_mm: float,
                 centre_z_mm: float) -> LinkInertia:
    """A uniform solid cylinder along the link's Z, centred at ``(0, 0, centre_z_mm)``.

    Its tensor about the centre: ``M r^2 / 2`` about Z, ``M (3 r^2 + L^2) / 12`` about X
    and Y [kg m^2].
    """
    r, length = radius_mm / MM_PER_M, length_mm / MM_PER_M
    across, axial = mass_kg * (3 * r**2 + length**2) / 12, mass_kg * r**2 / 2
    return LinkInertia(mass_kg, (0.0, 0.0, centre_z_mm),
                       ((across, 0.0, 0.0), (0.0, across, 0.0), (0.0, 0.0, axial)))


def _circle(radius_mm: float, angles_deg: tuple[float, ...]) -> np.ndarray:
    a = np.deg2rad(angles_deg)
    return np.column_stack([radius_mm * np.cos(a), radius_mm * np.sin(a), np.zeros(len(a))])


def stewart_mechanism(
    base_radius_mm: float = 500.0, platform_radius_mm: float = 300.0, height_mm: float = 600.0,
    stroke: float = 0.4,
) -> Mechanism:
    """The 6-UPS platform; leg lengths may vary by ``stroke`` times their home length.

    Every leg carries the mass model of the module docstring.
    """
    cylinder = leg_cylinder(CYLINDER_MASS_KG, CYLINDER_LENGTH_MM, CYLINDER_RADIUS_MM,
                            CYLINDER_LENGTH_MM / 2)
    rod = leg_cylinder(ROD_MASS_KG, ROD_LENGTH_MM, ROD_RADIUS_MM, -ROD_LENGTH_MM / 2)
    base = _circle(base_radius_mm, BASE_ANGLES_DEG)
    platform = _circle(platform_radius_mm, PLATFORM_ANGLES_DEG)
    centre = np.array([0.0, 0.0, height_mm])
    limbs = []
    for i, (b, g) in enumerate(zip(base, platform, strict=True)):
        leg = centre + g - b
        length = float(np.linalg.norm(leg))
        frame = _leg_frame(leg / length)
        lo, hi = -ANGLE_LIMIT_RAD, ANGLE_LIMIT_RAD
        joints = (
            Joint(f"u{i + 1}_x", "revolute", np.eye(4), AXES[0], lo, hi),
            Joint(f"u{i + 1}_y", "revolute", np.eye(4), AXES[1], lo, hi, inertia=cylinder),
            Joint(f"leg{i + 1}", "prismatic", np.eye(4), AXES[2], (1 - stroke) * length,
                  (1 + stroke) * length, inertia=rod),
            Joint(f"s{i + 1}_x", "revolute", np.eye(4), AXES[0], lo, hi),
            Joint(f"s{i + 1}_y", "revolute", np.eye(4), AXES[1], lo, hi),
            Joint(f"s{i + 1}_z", "revolute", np.eye(4), AXES[2], lo, hi),
        )
        limbs.append(Limb(f"leg{i + 1}", joints, base=transform_from(b, frame),
                          grasp=transform_from(g, frame)))
    return Mechanism("stewart", limbs)


def _parameters() -> dict[str, float]:
    """The arguments of :func:`stewart_mechanism` and their defaults."""
    return {name: float(p.default)
            for name, p in inspect.signature(stewart_mechanism).parameters.items()}


def _build(values: Mapping[str, float]) -> Mechanism:
    return stewart_mechanism(**values)


#: The Stewart platform as a built-in: the entry point ``stewart`` of group
#: ``dualarm_opt.mechanisms`` names it. Its studies actuate one joint per leg and follow
#: the trajectory ``stewart-lift``.
#:
#: :meta hide-value:
STEWART_PLUGIN = BuiltinMechanism("stewart", _build, _parameters,
                                  defaults=StudyDefaults(per_limb=1, trajectory="stewart-lift"))
