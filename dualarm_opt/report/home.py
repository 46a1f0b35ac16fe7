"""A found home configuration as text (``dualarm-opt home``)."""

from __future__ import annotations

import numpy as np

from dualarm_opt.home import HomeResult
from dualarm_opt.home.search import POSE_SOURCES
from dualarm_opt.mechanism import Mechanism
from dualarm_opt.rotations import rotvecs_from_matrices


def home_text(mechanism: Mechanism, result: HomeResult) -> list[str]:
    """The lines ``home`` prints: the platform pose, then per limb its home and figures."""
    rotvec = np.round(rotvecs_from_matrices(result.platform_rotation[None])[0], 12) + 0.0
    centre = np.round(result.platform_centre_mm, 9) + 0.0  # no -0.0
    lines = [f"{mechanism.name}: home at platform centre "
             f"({', '.join(f'{c:.1f}' for c in centre)}) mm, rotation vector "
             f"({', '.join(f'{c:.4g}' for c in rotvec)}) rad (seed {result.seed})", ""]
    header = (f"{'limb':<12}  {'min margin':>10}  {'position error':>14}  "
              f"{'angle error':>11}  {'conditioning':>12}")
    lines += [header, "-" * len(header)]
    for limb in result.limbs:
        lines.append(f"{limb.name:<12}  {limb.min_limit_margin:>10.4f}  "
                     f"{limb.position_error_mm:>11.2e} mm  {limb.orientation_error_rad:>7.2e} rad"
                     f"  {limb.conditioning:>12.4e}")
    lines.append("")
    for limb, joints in zip(result.limbs, mechanism.limbs, strict=True):
        lines.append(f"{limb.name}: q = " + ", ".join(
            f"{v + 0.0:.6f} {u}" for v, u in zip(limb.q, joints.joint_units, strict=True)))
        lines.append(f"{'':<{len(limb.name)}}  margins (fraction of each range) = "
                     + ", ".join(f"{m:.3f}" for m in limb.limit_margins))
    lines += ["", f"closure error {result.closure_error_mm:.2e} mm, "
              f"{result.closure_error_rad:.2e} rad; min limit margin "
              f"{result.min_limit_margin:.4f}; conditioning (worst limb) "
              f"{result.conditioning:.4e}",
              f"platform pose searched at: {POSE_SOURCES[result.pose_source]}"]
    return lines

