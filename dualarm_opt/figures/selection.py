"""Figures of a selection: Q per candidate under each solver, the trade-offs between criteria."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.axis import XAxis, YAxis
from matplotlib.container import BarContainer, ErrorbarContainer
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator, ScalarFormatter

from dualarm_opt.figures.trajectory import IntArray
from dualarm_opt.schemes import InputScheme
from dualarm_opt.selection import (
    CRITERIA,
    CRITERION_REGISTRY,
    CRITERION_UNITS,
    CriteriaResult,
    SelectionResult,
    pareto_set,
)
from dualarm_opt.units import unit_text

#: Font size [pt] of the captions beside points, and their distance from the point [pt].
_CAPTION_PT, _CAPTION_GAP_PT = 7.0, 9.0

def plot_scheme_indices(
    result: SelectionResult, marked: Mapping[str, InputScheme] | None = None
) -> Figure:
    """Q per candidate scheme, one panel per solver, relative to that solver's best.

    Horizontal bars, one row per candidate with its scheme label on the
    y axis (shared by the panels); each panel has its own linear axis in
    percent above the solver's best Q, so the differences within a solver
    are readable. For a stochastic solver the bars are the mean over seeds,
    relative to the best mean, with an error bar of one standard deviation
    over the seeds clipped at 0 (the legend says so) and each seed's value as
    a dot (a seed can lie below the best mean). ``marked`` names schemes to
    highlight (for example the paper's Table 1), by caption: their rows are
    shaded grey and captioned at the panels' right edge.
    """
    names = list(result.selections)
    rows = np.arange(len(result.candidates))
    # About page width (9-10 in for two solvers), so that the labels stay legible there.
    fig = Figure(figsize=(3.0 * len(names) + 3.4, 0.3 * len(rows) + 2.4),
                 layout="constrained")
    axes = np.atleast_1d(fig.subplots(1, len(names), sharey=True))
    for ax, name in zip(axes, names, strict=True):
        _scheme_panel(ax, result, name, rows)
        _mark_rows(ax, result.candidates, marked or {})
    axes[0].set_yticks(rows, [s.label for s in result.candidates], fontsize="small",
                       family="monospace")
    axes[0].set_ylim(len(rows) - 0.5, -0.5)  # the first candidate on top
    axes[0].set_ylabel("candidate scheme (actuated joints S<limb><joint>)")
    handles, labels = _unique_legend_entries(list(axes))
    fig.legend(handles, labels, loc="outside lower center", ncols=min(len(labels), 2),
               fontsize="small")
    fig.suptitle(f"Index Q per candidate, trajectory {result.trajectory.name} "
                 "(grey rows: the paper's best schemes)")
    return fig


def _scheme_panel(ax: Axes, result: SelectionResult, name: str, rows: IntArray) -> None:
    """One solver's bars of Q above its best [%], the best scheme(s) captioned ``best``."""
    study = result.seed_studies.get(name)
    if study is not None:
        q = np.array([[run.score_of(s).q_index for s in result.candidates] for run in study.runs])
        mean = np.array([study.mean_score_of(s).q_index for s in result.candidates])
        best = float(mean.min())
        percent = 100 * (mean / best - 1)
        spread = 100 * np.array([study.q_std[s] for s in result.candidates]) / best
        seeds = 100 * (q / best - 1)
        ax.barh(rows, percent, 0.7, color="C1", label=f"{name}: mean of {len(study.runs)} seeds")
        ax.errorbar(percent, rows, xerr=clipped_spread(percent, spread), fmt="none",
                    ecolor="k", elinewidth=1, capsize=2,
                    label="error bar: 1 std over the seeds, clipped at 0")
        for k, row in enumerate(seeds):
            ax.plot(row, rows, ".", color="k", ms=3,
                    label=f"{name}: each seed's Q (below 0: under the best mean)"
                    if k == 0 else None)
        reach = np.maximum(percent + spread, seeds.max(axis=0))
        ax.set_title(f"{name}: mean of {len(study.runs)} seeds")
        ax.set_xlabel(f"Q above the best mean Q [%]\n(best mean Q = {best:.3e} "
                      f"{unit_text(result.q_unit)})")
    else:
        selection = result.selections[name]
        values = np.array([selection.score_of(s).q_index for s in result.candidates])
        best = float(values.min())
        reach = 100 * (values / best - 1)
        ax.barh(rows, reach, 0.7, color="C0", label=f"{name}: single run")
        ax.set_title(f"{name}: single run")
        ax.set_xlabel(f"Q above the best Q [%]\n(best Q = {best:.3e} {unit_text(result.q_unit)})")
    for s in result.best_of(name):
        i = result.candidates.index(s)
        ax.annotate("best", (reach[i], i), xytext=(3, 0), textcoords="offset points",
                    ha="left", va="center", fontsize="small", color="C3")
    ax.set_xlim(right=1.3 * max(float(reach.max()), 1.0))  # room for the captions
    ax.xaxis.set_major_locator(MaxNLocator(4))  # few ticks: legible in a narrow panel
    ax.grid(axis="x", alpha=0.3)


def clipped_spread(percent: np.ndarray, spread: np.ndarray) -> np.ndarray:
    """Error bar lengths (2, n) of ``percent +- spread`` with the lower end clipped at 0.

    Parameters
    ----------
    percent
        Bar values [%] above the best (0 or more).
    spread
        Half-lengths of the error bars [%] (0 or more).

    Returns
    -------
    numpy.ndarray
        Lengths below and above each bar, as ``xerr`` of
        :meth:`~matplotlib.axes.Axes.errorbar` takes them: the lower one is at
        most the bar's value, so no error bar reaches below 0.
    """
    return np.stack([np.minimum(spread, np.maximum(percent, 0.0)), spread])


def _legend_rank(handle: Any) -> int:
    """Order of a panel's legend entries: the bars, then the error bars, then the rest."""
    if isinstance(handle, BarContainer):
        return 0
    return 1 if isinstance(handle, ErrorbarContainer) else 2


def _mark_rows(ax: Axes, candidates: Sequence[InputScheme],
               marked: Mapping[str, InputScheme]) -> None:
    """Shade the rows of the ``marked`` schemes grey and caption them at the right edge."""
    for caption, scheme in marked.items():
        if scheme in candidates:
            i = candidates.index(scheme)
            ax.axhspan(i - 0.45, i + 0.45, color="0.85", zorder=0)
            ax.annotate(caption, (1.0, i), xycoords=("axes fraction", "data"),
                        xytext=(-3, 0), textcoords="offset points", ha="right",
                        va="center", fontsize="small")


def _unique_legend_entries(axes: Sequence[Axes]) -> tuple[list[Any], list[str]]:
    """Every labelled artist of ``axes`` once, panel by panel (see :func:`_legend_rank`)."""
    found: dict[str, Any] = {}
    for ax in axes:
        entries = zip(*ax.get_legend_handles_labels(), strict=True)
        for handle, label in sorted(entries, key=lambda e: _legend_rank(e[0])):
            found.setdefault(label, handle)
    return list(found.values()), list(found)


def plot_pareto(
    result: CriteriaResult,
    panels: Sequence[tuple[str, str]],
    marked: Mapping[str, InputScheme] | None = None,
    title: str = "",
) -> Figure:
    """Trade-offs between criteria: one panel per pair, every candidate a point.

    Filled red: the Pareto set over *all* the result's criteria; a black
    line joins each panel's own two-criterion Pareto front. ``marked``
    names schemes to ring and caption (for example the paper's Table 1):
    the caption beside the ring is short, the legend (below the panels,
    off the points) names each marked scheme and the recommended one,
    which is starred. Axes name each criterion in words with its unit and
    direction (maximised or minimised); a small or large criterion is drawn
    in a power of ten that the axis label states (``[10⁻⁹ rad²/s⁴]``), so
    no offset text sits on the tick labels.
    """
    fig = Figure(figsize=(5.2 * len(panels), 5.6), layout="constrained")
    axes = np.atleast_1d(fig.subplots(1, len(panels)))
    member = np.array([s in result.pareto for s in result.candidates])
    shown = {c: s for c, s in (marked or {}).items() if s in result.candidates}
    names = ", ".join(criterion_name(c) for c in result.criteria)
    for ax, (a, b) in zip(axes, panels, strict=True):
        x = result.values[:, result.criteria.index(a)]
        y = result.values[:, result.criteria.index(b)]
        ax.plot(x[~member], y[~member], "o", color="0.6", ms=5, label="dominated")
        ax.plot(x[member], y[member], "o", color="C3", ms=6, label=f"Pareto set over {names}")
        front = pareto_set(np.stack([x, y], axis=1), (a, b))
        order = front[np.argsort(x[front])]
        ax.plot(x[order], y[order], "-", color="k", lw=0.8, label="the panel's own front")
        i = result.recommendation.index
        ax.plot(x[i], y[i], "*", color="gold", mec="k", ms=16,
                label=f"recommended: {result.candidates[i].label}")
        for caption, scheme in shown.items():
            k = result.candidates.index(scheme)
            ax.plot(x[k], y[k], "o", mfc="none", mec="C0", ms=13, mew=1.8,
                    label=f"blue ring, {caption}: {scheme.label}")
        ax.set_xlabel(criterion_label(a, _scale_axis(ax.xaxis, x), result.unit(a)))
        ax.set_ylabel(criterion_label(b, _scale_axis(ax.yaxis, y), result.unit(b)))
        ax.grid(alpha=0.3)
        _caption_points(ax, {c: (float(x[result.candidates.index(s)]),
                                  float(y[result.candidates.index(s)])) for c, s in shown.items()},
                        np.stack([x, y], axis=1))
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncols=2, fontsize="small")
    fig.suptitle(title or "Trade-offs between the criteria (blue rings: the paper's schemes)")
    return fig


_SUPERSCRIPTS = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


#: Values of a magnitude 10^e with |e| beyond this are drawn scaled by 10^e.
_PLAIN_DECADES = 3


def criterion_name(name: str) -> str:
    """The short name of a criterion in words (``"peak torque"`` for ``peak_torque``)."""
    return CRITERION_REGISTRY[name].short_name


def criterion_label(name: str, exponent: int = 0, unit: str | None = None) -> str:
    """An axis label of a criterion: the quantity in words, its unit and its direction.

    Parameters
    ----------
    name
        Criterion name (a key of :data:`~dualarm_opt.selection.criteria.CRITERIA`).
    exponent
        The axis shows the values divided by ``10**exponent``; the label says so.
    unit
        Its unit as a result gives it
        (:meth:`~dualarm_opt.selection.criteria_result.CriteriaResult.unit`);
        default the criterion's own
        (:data:`~dualarm_opt.selection.criteria.CRITERION_UNITS`).

    Returns
    -------
    str
        Two lines, for example ``Peak actuator torque [N m]`` or ``Q, summed
        acceleration variance [10⁻⁹ rad²/s⁴]``, then ``(smaller is better)``.
    """
    words = CRITERION_REGISTRY[name].title
    given = CRITERION_UNITS[name] if unit is None else unit
    scale = "10" + str(exponent).translate(_SUPERSCRIPTS) if exponent else ""
    if given == "1":
        shown = f" (dimensionless, in units of {scale})" if scale else " (dimensionless)"
    else:
        shown = f" [{scale} {unit_text(given)}]" if scale else f" [{unit_text(given)}]"
    direction = "larger is better" if CRITERIA[name] else "smaller is better"
    return f"{words}{shown}\n({direction})"


def _scale_axis(axis: XAxis | YAxis, values: np.ndarray) -> int:
    """Draw ``axis`` in a power of ten of ``values`` without offset text; return its exponent.

    Values of magnitude within 10^-3..10^3 are drawn as they are (exponent
    0); others in units of ``10**exponent``, which the axis label must state.
    """
    finite = np.abs(values[np.isfinite(values)])
    largest = float(finite.max()) if finite.size else 0.0
    exponent = int(np.floor(np.log10(largest))) if largest > 0 else 0
    if abs(exponent) <= _PLAIN_DECADES:
        exponent = 0
    formatter = ScalarFormatter(useOffset=False)
    formatter.set_powerlimits((exponent, exponent) if exponent else (-99, 99))
    axis.set_major_formatter(formatter)
    axis.get_offset_text().set_visible(False)
    return exponent


def _caption_points(ax: Axes, captions: Mapping[str, tuple[float, float]],
                    points: np.ndarray) -> None:
    """Caption points beside them, inside the axes, where they cover the fewest points.

    Parameters
    ----------
    ax
        The axes, with every point drawn (its limits are fixed here, as
        autoscaling sets them, so the captions stay where they are placed).
    captions
        Per caption, the data point it names; captions of points that
        coincide are stacked in one box.
    points
        Every point of the panel (n, 2), to keep the captions off them.
    """
    ax.autoscale_view()
    ax.set_xlim(ax.get_xlim())
    ax.set_ylim(ax.get_ylim())
    px_per_pt = ax.figure.dpi / 72
    groups: list[tuple[list[str], tuple[float, float]]] = []
    for caption, xy in captions.items():
        near = [g for g in groups if np.hypot(*np.subtract(ax.transData.transform(g[1]),
                                                           ax.transData.transform(xy))) < 4]
        if near:
            near[0][0].append(caption)
        else:
            groups.append(([caption], xy))
    cloud = ax.transData.transform(points)
    for names, xy in groups:
        size = (0.6 * _CAPTION_PT * max(map(len, names)) * px_per_pt,
                1.3 * _CAPTION_PT * len(names) * px_per_pt)
        sx, sy = _caption_side(ax, ax.transData.transform(xy), size, cloud,
                               _CAPTION_GAP_PT * px_per_pt)
        ax.annotate("\n".join(names), xy, xytext=(sx * _CAPTION_GAP_PT, sy * _CAPTION_GAP_PT),
                    textcoords="offset points", ha="left" if sx > 0 else "right",
                    va="bottom" if sy > 0 else "top", fontsize=_CAPTION_PT, color="C0",
                    bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none",
                          "alpha": 0.7})


def _caption_side(ax: Axes, at: np.ndarray, size: tuple[float, float], cloud: np.ndarray,
                  gap: float) -> tuple[int, int]:
    """The corner (+-1, +-1) beside display point ``at`` whose caption box fits best.

    A box of ``size`` [px] inside the axes comes first, then the fewest
    points of ``cloud`` [px] under it, then the side facing the axes' middle.
    """
    box = ax.bbox
    middle = np.array([(box.x0 + box.x1) / 2, (box.y0 + box.y1) / 2])
    ranked = []
    for sx, sy in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
        x0 = at[0] + gap if sx > 0 else at[0] - gap - size[0]
        y0 = at[1] + gap if sy > 0 else at[1] - gap - size[1]
        x1, y1 = x0 + size[0], y0 + size[1]
        inside = box.x0 <= x0 and x1 <= box.x1 and box.y0 <= y0 and y1 <= box.y1
        covered = int(np.sum((cloud[:, 0] > x0 - 4) & (cloud[:, 0] < x1 + 4)
                             & (cloud[:, 1] > y0 - 4) & (cloud[:, 1] < y1 + 4)))
        facing = -float(np.dot((sx, sy), middle - at))
        ranked.append(((not inside, covered, facing), (sx, sy)))
    return min(ranked)[1]

