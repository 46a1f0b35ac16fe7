"""The figure of a design grid: its criterion around the optimum (``dualarm-opt design --grid``)."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from dualarm_opt.design import DesignResult
from dualarm_opt.design.grid import GridResult

#: Space around the grid in its figure, a fraction of each axis' span: markers at a
#: corner of the bounds stay whole.
FIGURE_MARGIN = 0.05


def grid_figure(grid: GridResult, result: DesignResult, default: dict[str, float]) -> Figure:
    """Contours of the grid's criterion (log scale) over its first two parameters.

    The optimum, the best grid point and the mechanism's own design are
    marked above the contours and unclipped, inside margins of
    :data:`FIGURE_MARGIN` of each axis' span: an optimum at a corner of the
    bounds (where it often is) stays in sight.
    """
    x_name, y_name = grid.names[:2]
    x, y = grid.axes[0], grid.axes[1]
    values = grid.objective.reshape(x.size, y.size).T
    figure = Figure(figsize=(6.4, 4.8), layout="constrained")
    axes = figure.subplots()
    with np.errstate(divide="ignore", invalid="ignore"):
        shown = np.log10(values)
    if np.isfinite(shown).sum() >= 4:
        filled = axes.contourf(x, y, np.ma.masked_invalid(shown), levels=12, cmap="viridis")
        figure.colorbar(filled, ax=axes, label=f"log10 {result.objective_name} [{result.unit}]")
    if np.any(np.isfinite(grid.objective)):
        point = grid.values(grid.best)
        axes.plot(point[x_name], point[y_name], "ks", fillstyle="none", markersize=12,
                  markeredgewidth=1.5, label="best grid point", zorder=4, clip_on=False)
    if x_name in default and y_name in default:
        axes.plot(default[x_name], default[y_name], "wo", markeredgecolor="k",
                  label="mechanism's own design", zorder=5, clip_on=False)
    axes.plot(result.parameters[x_name], result.parameters[y_name], "r*", markersize=14,
              markeredgecolor="k", label="optimum (NLP)", zorder=6, clip_on=False)
    for set_limits, name, values_on_axis in ((axes.set_xlim, x_name, x),
                                             (axes.set_ylim, y_name, y)):
        marked = [result.parameters[name], *([default[name]] if name in default else [])]
        low, high = min(values_on_axis.min(), *marked), max(values_on_axis.max(), *marked)
        pad = FIGURE_MARGIN * float(high - low)
        set_limits(float(low) - pad, float(high) + pad)
    axes.set(xlabel=x_name, ylabel=y_name, title=f"{len(grid.status)} fixed-design NLPs")
    axes.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=3, fontsize="small")
    return figure
