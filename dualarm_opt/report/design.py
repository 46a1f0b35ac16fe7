"""A design as files and text (``dualarm-opt design``): design.json, paths.csv, grid.csv, figure."""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from dualarm_opt.design import CandidateDesign, DesignResult
from dualarm_opt.design.grid import GridResult
from dualarm_opt.design.spec import DesignSpec
from dualarm_opt.mechanism import Mechanism
from dualarm_opt.outputs import ResultFolder, csv_text, write_atomic
from dualarm_opt.report.ik import joint_columns
from dualarm_opt.trajectory import Trajectory


def _number(value: float) -> float | None:
    """A JSON number, or null for NaN."""
    return None if math.isnan(value) else float(value)


def design_json(result: DesignResult, grid: GridResult | None = None,
                candidates: Sequence[CandidateDesign] = ()) -> dict[str, Any]:
    """``design.json``: the optimum, the default design, the re-evaluation and every start.

    With ``candidates`` (``scheme = "candidates"``), also every candidate's
    optimum, ranked (the top-level keys are the best candidate's).
    """
    out: dict[str, Any] = {
        "parameters": result.parameters,
        "objective": _number(result.objective),
        "objective_name": result.objective_name,
        "unit": result.unit,
        "objective_default": _number(result.objective_default),
        "reevaluated": _number(result.reevaluated),
        "status": result.status,
        "iterations": result.iterations,
        "time_s": result.time_s,
        "closure_mm": _number(result.check.closure_mm),
        "closure_rad": _number(result.check.closure_rad),
        "min_margin": _number(result.check.min_margin),
        "starts": [{"start": s.start, "parameters": s.parameters,
                    "objective": _number(s.objective), "status": s.status,
                    "feasible": s.feasible, "closure_mm": _number(s.closure_mm),
                    "iterations": s.iterations, "time_s": s.time_s}
                   for s in result.starts],
    }
    if candidates:
        out["candidates"] = [
            {"scheme": list(c.scheme),
             "objective": _number(c.result.objective) if c.result else None,
             "parameters": c.result.parameters if c.result else None,
             "reevaluated": _number(c.result.reevaluated) if c.result else None,
             "status": c.result.status if c.result else c.error} for c in candidates]
    if grid is not None:
        best = _grid_best(grid)
        out["grid"] = {"parameters": None if best is None else grid.values(best),
                       "best_objective": None if best is None else float(grid.objective[best]),
                       "points": len(grid.status),
                       "feasible": int(np.isfinite(grid.objective).sum()), "time_s": grid.time_s}
    return out


def _grid_best(grid: GridResult) -> int | None:
    """The best feasible grid point, or None when no point is feasible."""
    return grid.best if np.any(np.isfinite(grid.objective)) else None


def path_rows(mechanism: Mechanism, trajectories: Sequence[Trajectory],
              paths: Sequence[np.ndarray]) -> list[dict[str, Any]]:
    """``paths.csv`` rows in the format of ``ik --out``, with a ``trajectory`` column first."""
    columns = joint_columns(mechanism)
    return [{"trajectory": t.name, "point": i, **dict(zip(columns, q.tolist(), strict=True))}
            for t, path in zip(trajectories, paths, strict=True) for i, q in enumerate(path)]


def grid_rows(grid: GridResult, names: Sequence[str]) -> list[dict[str, Any]]:
    """``grid.csv`` rows: every parameter, the criterion (empty where infeasible), the status."""
    return [{**dict(zip(names, p.tolist(), strict=True)),
             "objective": "" if math.isnan(v) else float(v), "status": s}
            for p, v, s in zip(grid.points, grid.objective, grid.status, strict=True)]


def write_design(folder: ResultFolder, mechanism: Mechanism, spec: DesignSpec,
                 result: DesignResult, grid: GridResult | None,
                 candidates: Sequence[CandidateDesign], defaults: dict[str, float]) -> None:
    """Write design.json, paths.csv and, with a grid, grid.csv and grid.png into ``folder``."""
    write_atomic(folder.path("design.json"),
                 json.dumps(design_json(result, grid, candidates), indent=2, allow_nan=False))
    write_atomic(folder.path("paths.csv"),
                 csv_text(path_rows(mechanism, spec.trajectories, result.paths)))
    if grid is not None:
        write_atomic(folder.path("grid.csv"), csv_text(grid_rows(grid, grid.all_names)))
        from dualarm_opt.figures.design import grid_figure  # matplotlib: only with a grid

        grid_figure(grid, result, defaults).savefig(folder.path("grid.png"), dpi=100)


def design_text(result: DesignResult, grid: GridResult | None = None) -> list[str]:
    """A few lines: the optimum, its criterion against the own design's and the grid's.

    Every design criterion is minimised, so each comparison says whether the
    optimum is lower (better) and by what factor: against the same NLP at the
    mechanism's own design (both with the NLP's optimised paths) and against
    the grid's best. The value through the exact tracker stands apart: its
    paths are not optimised, so it compares with neither.
    """
    shown = ", ".join(f"{n} = {v:.3f}" for n, v in result.parameters.items())
    feasible = sum(s.feasible for s in result.starts)
    default = result.objective_default
    own = (f" against {default:.6g} at the mechanism's own design "
           f"({_verdict(result.objective, default)})" if math.isfinite(default) else
           "; the mechanism's own design cannot follow the trajectories")
    lines = [f"optimum: {shown} ({feasible} of {len(result.starts)} starts feasible, "
             f"{result.time_s:.1f} s)",
             f"{result.objective_name} [{result.unit}], lower is better; with the NLP's "
             f"optimised paths: {result.objective:.6g} at the optimum{own}",
             f"the optimum through the exact tracker's paths (not optimised): "
             f"{result.reevaluated:.6g}",
             f"closure {result.check.closure_mm:.1e} mm, margin {result.check.min_margin:.3g}"]
    if grid is not None:
        best = _grid_best(grid)
        if best is None:
            lines.append(f"grid: no feasible point of {len(grid.status)} in {grid.time_s:.1f} s")
        else:
            value = float(grid.objective[best])
            lines.append(f"grid: best {value:.6g} of {len(grid.status)} points in "
                         f"{grid.time_s:.1f} s (the optimum: {_verdict(result.objective, value)})")
    return lines


def _verdict(value: float, other: float) -> str:
    """A minimised ``value`` against ``other``: better, worse or equal, and the ratio."""
    if value == other:
        return "equal"
    return f"{'better' if value < other else 'worse'}, {value / other:.3g} times it"
