"""Loads and margins of schemes at one configuration as JSON and text (``dualarm-opt statics``)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.mechanism import Mechanism
from dualarm_opt.physics.actuator_kinds import scheme_kinds
from dualarm_opt.physics.statics import Payload, SchemeStatics
from dualarm_opt.report.schemes import json_number, left_out_line, scheme_json, scheme_table
from dualarm_opt.schemes import InputScheme


def statics_json(mechanism: Mechanism, statics: Sequence[SchemeStatics]) -> list[dict[str, Any]]:
    """Each scheme's loads and margins at one configuration, for ``statics --json``.

    A scheme singular there has ``"singular": true`` and null torques (infinite).
    """
    return [
        {**scheme_json(s.scheme, mechanism),
         "torques": [json_number(t) for t in s.torques[0]],
         "torque_units": ["N" if p else "N m"
                          for p in mechanism.prismatic[list(s.scheme.positions)]],
         "singularity_margin": float(s.singularity_margin[0]),
         "transmission": float(s.transmission[0]),
         "transmission_condition": json_number(s.transmission_condition[0]),
         "singular": bool(np.isinf(s.torques[0]).any())}
        for s in statics]



def statics_text(mechanism: Mechanism, where: str, centre_mm: FloatArray, payload: Payload,
                 schemes: Sequence[InputScheme], statics: Sequence[SchemeStatics],
                 top: int | None = None) -> str:
    """``statics``: the pose and payload, each scheme's margin, transmission and loads.

    With ``top``, only the ``top`` schemes of smallest peak load, smallest
    first: the peak torque [N m] (the peak force [N] where every actuator is
    prismatic); where the schemes have actuators of both kinds, the sum of
    the peak torque and the peak force, each over its largest among the
    schemes (a torque and a force are not compared), a singular scheme last.
    """
    lines = [f"{mechanism.name} at {where}: platform centre "
             f"({', '.join(f'{c:.1f}' for c in centre_mm)}) mm, payload {payload.mass_kg:g} kg "
             f"at ({', '.join(f'{c:g}' for c in payload.com_mm)}) mm in the platform frame"]
    if not statics:
        return "\n".join([*lines, "The mechanism has no candidate scheme at its reference "
                           "configuration."])
    kinds = scheme_kinds(mechanism.joint_units, [s.scheme for s in statics])
    both = len(kinds) == 2
    torques = np.array([s.peak_torque for s in statics])
    forces = np.array([s.peak_force for s in statics])
    peaks = forces if kinds == {"prismatic"} else torques
    rows = (list(range(len(statics))) if top is None
            else [int(i) for i in np.argsort(_load_order(torques, forces) if both else peaks,
                                             kind="stable")[:top]])
    shown = [statics[i] for i in rows]
    if top is not None:
        loads = ("peak torque and force, each relative to its largest" if both
                 else "peak |load|")
        lines.append(f"the {len(rows)} of {len(statics)} candidate schemes with the smallest "
                     f"{loads}, smallest first (ties in candidate order):")
    extra = {"margin": [f"{s.singularity_margin[0]:.3e}" for s in shown],
             "transmission": [f"{s.transmission[0]:.3e}" for s in shown]}
    if both:
        extra["peak torque [N m]"] = [f"{torques[i]:.4g}" for i in rows]
        extra["peak force [N]"] = [f"{forces[i]:.4g}" for i in rows]
    else:
        extra["peak |load|"] = [f"{peaks[i]:.4g}" for i in rows]
    lines += [scheme_table([schemes[i] for i in rows], extra),
              *left_out_line(len(statics) - len(shown), "schemes",
                             "without --top the table lists every one"),
              "", "Actuator loads [N m, N for prismatic joints], in the order of each scheme's "
              "joints:"]
    lines += [f"{k + 1:>3}  " + "  ".join(f"{round(t, 2) + 0.0:9.2f}" for t in s.torques[0])
              for k, s in enumerate(shown)]
    return "\n".join(lines)


def _load_order(torques: FloatArray, forces: FloatArray) -> FloatArray:
    """Each scheme's peak torque and force over their largest finite values, summed.

    Infinite for a singular scheme (infinite loads); a kind whose loads are
    all 0 adds 0.
    """
    total = np.zeros(torques.shape)
    for peaks in (torques, forces):
        finite = peaks[np.isfinite(peaks)]
        largest = float(finite.max()) if finite.size else 0.0
        with np.errstate(invalid="ignore"):
            total += np.where(np.isfinite(peaks), peaks / largest if largest > 0 else 0.0, np.inf)
    return total


def statics_report_json(mechanism: Mechanism, where: str, q: FloatArray,
                        centre_mm: FloatArray, payload: Payload,
                        statics: Sequence[SchemeStatics]) -> dict[str, Any]:
    """``statics --json``: the configuration, the payload and every scheme's figures."""
    return {"mechanism": mechanism.name, "configuration": where,
            "q": q.tolist(), "joint_units": list(mechanism.joint_units),
            "platform_centre_mm": centre_mm.tolist(),
            "payload": {"mass_kg": payload.mass_kg, "com_mm": list(payload.com_mm)},
            "schemes": statics_json(mechanism, statics)}
