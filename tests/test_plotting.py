"""Figures: the content a reader relies on is there (views, scales, labels, marks)."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.container import ErrorbarContainer
from mpl_toolkits.mplot3d import Axes3D

from dualarm_opt.figures.selection import (
    clipped_spread,
    criterion_label,
    plot_pareto,
    plot_scheme_indices,
)
from dualarm_opt.figures.trajectory import (
    numbered_label,
    plot_joint_motion,
    plot_planned_vs_solved,
    plot_robot,
)
from dualarm_opt.paper.figures import motion_title
from dualarm_opt.paper.physics import BEYOND_CRITERIA
from dualarm_opt.paper.published import PAPER_TABLE1
from dualarm_opt.paper.report.beyond import beyond_section
from dualarm_opt.paper.robot import PAPER_DEFAULTS
from dualarm_opt.paper.tables import best_labels
from dualarm_opt.paper.trajectories import paper_trajectory
from dualarm_opt.physics.motion import joint_motion
from dualarm_opt.physics.statics import Payload
from dualarm_opt.schemes import InputScheme
from dualarm_opt.selection import CRITERIA, select_scheme
from dualarm_opt.trajectory import from_poses

#: Joints per limb of the paper robot, for the schemes' labels.
PAPER = (7, 7)


@pytest.fixture(scope="module")
def selection(paper):
    short = from_poses(paper_trajectory("z1000").centres_mm[:10])
    return select_scheme(paper, short, solvers=("pso", "ipopt"), seeds=(0, 1), workers=1,
                         solver_options={"pso": {"n_particles": 30, "iterations": 10,
                                                 "position_tol_mm": 5000.0}},
                         study_defaults=PAPER_DEFAULTS)


def test_joint_labels() -> None:
    assert [numbered_label(j, PAPER) for j in (1, 7, 8, 14)] == ["1 (S11)", "7 (S17)",
                                                                 "8 (S21)", "14 (S27)"]
    assert numbered_label(12, (6, 10)) == "12 (S2.6)"  # a limb of 10 joints: S<limb>.<joint>


def test_fig4_has_top_and_side_views_and_a_symlog_error_axis(paper, selection) -> None:
    fig = plot_planned_vs_solved(paper, {n: s.ik for n, s in selection.selections.items()})
    top, side, err = fig.axes
    assert side.get_ylabel() == "Z [mm]" and top.get_ylabel() == "Y [mm]"
    assert err.get_yscale() == "symlog"
    planned = next(line for line in top.get_lines() if line.get_label() == "planned")
    assert planned.get_zorder() > max(line.get_zorder() for line in top.get_lines()
                                      if line is not planned)  # drawn on top
    ipopt = next(line for line in err.get_lines() if line.get_label().startswith("ipopt: worst"))
    assert np.all(ipopt.get_ydata() >= 0)  # not clipped to a floor


def test_joint_motion_shows_angles_arm_2_numbers_and_actuated_joints(paper, selection) -> None:
    ik = selection.selections["ipopt"].ik
    scheme = InputScheme((1, 2, 3, 4, 9, 10, 11, 14), 48, PAPER)
    fig = plot_joint_motion(joint_motion(ik.q, ik.trajectory), paper, 2, "arm 2", scheme)
    assert [ax.get_ylabel().split(" [")[0] for ax in fig.axes] == [
        "joint angle", "joint velocity", "joint acceleration"]
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert labels[0] == "8 (S21) t1" and labels[1] == "9 (S22) t2, actuated"
    assert sum("actuated" in label for label in labels) == 4
    styles = {(line.get_linestyle(), line.get_color()) for line in fig.axes[0].get_lines()}
    assert len(styles) == 7  # coinciding curves stay distinguishable


def test_scheme_indices_one_panel_per_solver_with_labels_and_paper_marks(selection) -> None:
    marks = {f"paper {t}": s for t, s in PAPER_TABLE1.items()}
    fig = plot_scheme_indices(selection, marks)
    axes = fig.axes
    assert len(axes) == 2
    assert axes[0].get_title() == "pso: mean of 2 seeds" and axes[1].get_title().startswith("ipopt")
    assert all("[%]" in ax.get_xlabel() and "rad²/s⁴" in ax.get_xlabel() for ax in axes)
    ticks = [t.get_text() for t in axes[0].get_yticklabels()]
    assert ticks == [s.label for s in selection.candidates]  # one line per scheme, on the y axis
    assert axes[0].get_ylim()[0] > axes[0].get_ylim()[1]  # the first candidate on top
    captions = {t.get_text() for ax in axes for t in ax.texts}
    assert {"paper z0", "paper z1000", "best"} <= captions
    spreads = [any(isinstance(c, ErrorbarContainer) for c in ax.containers) for ax in axes]
    assert spreads == [True, False]  # the PSO's spread over seeds, none for IPOPT


def _draw(fig):
    FigureCanvasAgg(fig).draw()
    return fig.canvas.get_renderer()


def _inside(inner, outer, slack_px: float = 1.0) -> bool:
    return (inner.x0 >= outer.x0 - slack_px and inner.x1 <= outer.x1 + slack_px
            and inner.y0 >= outer.y0 - slack_px and inner.y1 <= outer.y1 + slack_px)


def test_scheme_indices_are_legible_and_no_error_bar_goes_below_zero(selection) -> None:
    fig = plot_scheme_indices(selection, {f"paper {t}": s for t, s in PAPER_TABLE1.items()})
    renderer = _draw(fig)
    pso = fig.axes[0]
    bars = next(c for c in pso.containers if isinstance(c, ErrorbarContainer))
    segments = np.concatenate(bars.lines[2][0].get_segments())
    assert segments[:, 0].min() >= 0.0  # clipped at 0 on the "% above the best" axis
    study = selection.seed_studies["pso"]
    assert any(study.q_std[s] > study.mean_score_of(s).q_index - study.mean_scores[0].q_index
               for s in selection.candidates)  # so there was something to clip
    legend = fig.legends[0]
    assert any("clipped at 0" in t.get_text() for t in legend.get_texts())
    assert _inside(legend.get_window_extent(renderer), fig.bbox)
    for label in pso.get_yticklabels():
        assert label.get_fontsize() >= 8 and "\n" not in label.get_text()
    for ax in fig.axes:  # the captions at the right edge stay inside their panel
        for text in ax.texts:
            assert _inside(text.get_window_extent(renderer), ax.get_window_extent(renderer))


def test_clipped_spread_keeps_the_upper_length_and_stops_at_zero() -> None:
    lower, upper = clipped_spread(np.array([0.0, 3.0, 10.0]), np.array([2.0, 5.0, 4.0]))
    np.testing.assert_array_equal(lower, [0.0, 3.0, 4.0])
    np.testing.assert_array_equal(upper, [2.0, 5.0, 4.0])


def test_robot_picture_draws_both_arms_at_three_points(paper, selection) -> None:
    fig = plot_robot(paper, selection.selections["ipopt"].ik)
    ax = fig.axes[0]
    assert isinstance(ax, Axes3D)
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert sum(text.startswith("point ") for text in legend) == 3


def test_joint_points_run_from_the_base_to_the_grasp_point(paper, reference,
                                                           random_configurations) -> None:
    for q in random_configurations:
        grasp, _ = reference.tool_poses(q)
        for arm, points in enumerate(paper.joint_points(q)):
            np.testing.assert_allclose(points[-1], grasp[arm], atol=1e-9)
            np.testing.assert_allclose(points[0], reference.base_positions_mm[arm])
            links = np.linalg.norm(np.diff(points, axis=0), axis=1)
            links = links[links > 1e-9]  # joints without an offset add no link
            np.testing.assert_allclose(links, [1200.0] * 3 + [200.0], atol=1e-9)


@pytest.fixture(scope="module")
def physics(paper):
    short = from_poses(paper_trajectory("z0").centres_mm[:12])
    return select_scheme(paper, short, solvers=("ipopt",), criteria=BEYOND_CRITERIA,
                         payload=Payload(mass_kg=20.0), study_defaults=PAPER_DEFAULTS)


#: Two panels of the Pareto figure: Q (drawn in 10^-9) against torque, torque against margin.
PANELS = (("q_paper", "peak_torque"), ("peak_torque", "singularity_margin"))


def test_pareto_figure_marks_the_set_the_paper_schemes_and_the_recommendation(physics) -> None:
    result = physics.selections["ipopt"].criteria
    panels = PANELS
    marks = {f"paper {t}": s for t, s in PAPER_TABLE1.items()}
    fig = plot_pareto(result, panels, marks)
    assert len(fig.axes) == 2
    assert "N m" in fig.axes[0].get_ylabel() and "smaller is better" in fig.axes[0].get_ylabel()
    assert "larger is better" in fig.axes[1].get_ylabel()
    legend = [t.get_text() for t in fig.legends[0].get_texts()]
    assert f"recommended: {result.recommended.label}" in legend
    assert {f"blue ring, {c}: {s.label}" for c, s in marks.items()} <= set(legend)
    for ax, (a, b) in zip(fig.axes, panels, strict=True):
        red = next(line for line in ax.lines if line.get_color() == "C3")
        points = sorted(zip(red.get_xdata(), red.get_ydata(), strict=True))
        expected = sorted((result.value(s, a), result.value(s, b)) for s in result.pareto)
        np.testing.assert_allclose(points, expected)
        star = next(line for line in ax.lines if line.get_marker() == "*")
        assert star.get_xdata()[0] == result.value(result.recommended, a)
        captions = "\n".join(t.get_text() for t in ax.texts).splitlines()
        assert sorted(captions) == ["paper z0", "paper z1000"]  # coinciding ones in one box


def test_pareto_axes_name_quantities_and_units_in_words_without_offset_text(physics) -> None:
    fig = plot_pareto(physics.selections["ipopt"].criteria, PANELS)
    _draw(fig)
    q = physics.selections["ipopt"].criteria.values[:, 0]
    exponent = int(np.floor(np.log10(q.max())))  # -11 on this short path
    q_axis, torque_axis = fig.axes[0].get_xlabel(), fig.axes[0].get_ylabel()
    power = "10" + str(exponent).replace("-", "\N{SUPERSCRIPT MINUS}").translate(
        str.maketrans("0123456789", "⁰¹²³⁴⁵⁶⁷⁸⁹"))
    assert q_axis.startswith(f"Q, summed acceleration variance [{power} rad²/s⁴]")
    assert torque_axis.startswith("Peak actuator torque [N m]")
    assert fig.axes[1].get_ylabel().startswith("Singularity margin (dimensionless)")
    for ax in fig.axes:
        for label in (ax.get_xlabel(), ax.get_ylabel()):
            assert "_" not in label and "^" not in label
        for axis in (ax.xaxis, ax.yaxis):  # the power of ten is in the label, not on the ticks
            offset = axis.get_offset_text()
            assert not offset.get_visible() or not offset.get_text()
    ticks = [float(t.get_text().replace("\N{MINUS SIGN}", "-"))
             for t in fig.axes[0].get_xticklabels() if t.get_text()]
    scaled = q / 10.0**exponent  # the ticks are in units of the label's power of ten
    assert scaled.min() - 1 < min(ticks) and max(ticks) < scaled.max() + 1


def test_pareto_legend_and_captions_lie_inside_the_figure_off_the_panels(physics) -> None:
    marks = {f"paper {t}": s for t, s in PAPER_TABLE1.items()}
    fig = plot_pareto(physics.selections["ipopt"].criteria, (*PANELS, PANELS[0][::-1]), marks)
    renderer = _draw(fig)
    legend = fig.legends[0].get_window_extent(renderer)
    assert _inside(legend, fig.bbox)
    for ax in fig.axes:
        assert not legend.overlaps(ax.get_window_extent(renderer))  # off every point
        assert ax.texts
        for text in ax.texts:
            assert _inside(text.get_window_extent(renderer), ax.get_window_extent(renderer))


def test_criterion_labels_cover_every_criterion_in_words() -> None:
    for name in CRITERIA:
        label = criterion_label(name)
        assert "_" not in label and "^" not in label and label[0].isupper()
        assert label.endswith("is better)")
    assert criterion_label("transmission", -3).startswith(
        "Transmission index (dimensionless, in units of 10⁻³)")


def test_motion_title_names_the_ranking_and_the_seed_drawn(selection) -> None:
    study = selection.seed_studies["pso"]
    pso = motion_title(1, "z1000", selection.selections["pso"], study)
    assert "the joint curves of seed 0" in pso
    assert (f"bold: {study.mean_best[0].label}, the best scheme by Q averaged over the 2 seeds "
            "(0, 1)") in pso
    assert f"seed 0's own best: {best_labels(selection.selections['pso'])}" in pso
    ipopt = motion_title(2, "z1000", selection.selections["ipopt"])
    assert "seed" not in ipopt
    best = selection.selections["ipopt"].best[0].label
    assert f"bold: {best}, the best scheme by Q of this run" in ipopt


def test_report_states_the_tie_rule_and_writes_units_one_way(physics) -> None:
    text = "\n".join(beyond_section({"short": physics}))
    assert "relative to the larger of the two (|a - b| <= 1e-6 max(|a|, |b|))" in text
    assert "rad^2" not in text and "rad2/s4" not in text


def _failing_figure():
    raise RuntimeError("figure 2 cannot be drawn")


def test_figures_drawn_in_processes_equal_those_drawn_here(selection, paper, tmp_path) -> None:
    from functools import partial

    from dualarm_opt.figures.saving import FigureJob, save_figures

    iks = {name: s.ik for name, s in selection.selections.items()}
    draws = [partial(plot_planned_vs_solved, paper, iks), partial(plot_robot, paper, iks["ipopt"]),
             partial(plot_scheme_indices, selection, {})]
    for workers in (1, 2):
        (tmp_path / str(workers)).mkdir()
        save_figures([FigureJob(d, tmp_path / str(workers) / f"{k}.png")
                      for k, d in enumerate(draws)], workers)
    for k in range(len(draws)):
        name = f"{k}.png"
        assert (tmp_path / "2" / name).read_bytes() == (tmp_path / "1" / name).read_bytes()
    with pytest.raises(RuntimeError, match="figure 2 cannot be drawn"):
        save_figures([FigureJob(draws[1], tmp_path / "a.png"),
                      FigureJob(_failing_figure, tmp_path / "b.png")], 2)
