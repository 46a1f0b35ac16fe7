"""Figures: the content a reader relies on is there (views, scales, labels, marks)."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.container import ErrorbarContainer
from mpl_toolkits.mplot3d import Axes3D

from dualarm_opt.metrics import joint_motion
from dualarm_opt.paper import PAPER_TABLE1
from dualarm_opt.plotting import (
    numbered_label,
    plot_joint_motion,
    plot_pareto,
    plot_planned_vs_solved,
    plot_robot,
    plot_scheme_indices,
)
from dualarm_opt.screws import InputScheme
from dualarm_opt.selection import select_scheme
from dualarm_opt.trajectory import from_poses, paper_trajectory

#: Joints per limb of the paper robot, for the schemes' labels.
PAPER = (7, 7)


@pytest.fixture(scope="module")
def selection(paper):
    short = from_poses(paper_trajectory("z1000").centres_mm[:10])
    return select_scheme(paper, short, ("pso", "ipopt"), seeds=(0, 1), workers=1,
                         solver_options={"pso": {"n_particles": 30, "iterations": 10,
                                                 "position_tol_mm": 5000.0}})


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
    fig = plot_joint_motion(joint_motion(ik.q_rad, ik.trajectory), paper, 2, "arm 2", scheme)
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
    axes = [ax for ax in fig.axes if ax.get_ylabel()]
    assert len(axes) == 2 and "pso" in axes[0].get_ylabel() and "ipopt" in axes[1].get_ylabel()
    ticks = [t.get_text() for t in axes[-1].get_xticklabels()]
    assert ticks == [s.label for s in selection.candidates]
    captions = {t.get_text() for ax in axes for t in ax.texts}
    assert {"paper z0", "paper z1000", "best"} <= captions
    spreads = [any(isinstance(c, ErrorbarContainer) for c in ax.containers) for ax in axes]
    assert spreads == [True, False]  # the PSO's spread over seeds, none for IPOPT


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


def test_pareto_figure_marks_the_set_the_paper_schemes_and_the_recommendation(paper) -> None:
    from dualarm_opt.statics import Payload

    short = from_poses(paper_trajectory("z0").centres_mm[:12])
    criteria = ("q_paper", "peak_torque", "singularity_margin")
    result = select_scheme(paper, short, ("ipopt",), criteria=criteria,
                           payload=Payload(mass_kg=20.0)).selections["ipopt"].criteria
    panels = (("q_paper", "peak_torque"), ("peak_torque", "singularity_margin"))
    marks = {f"paper {t}": s for t, s in PAPER_TABLE1.items()}
    fig = plot_pareto(result, panels, marks)
    assert len(fig.axes) == 2
    assert "N m" in fig.axes[0].get_ylabel() and "smaller is better" in fig.axes[0].get_ylabel()
    assert "larger is better" in fig.axes[1].get_ylabel()
    for ax, (a, b) in zip(fig.axes, panels, strict=True):
        red = next(line for line in ax.lines if line.get_color() == "C3")
        points = sorted(zip(red.get_xdata(), red.get_ydata(), strict=True))
        expected = sorted((result.value(s, a), result.value(s, b)) for s in result.pareto)
        np.testing.assert_allclose(points, expected)
        star = next(line for line in ax.lines if line.get_marker() == "*")
        assert star.get_xdata()[0] == result.value(result.recommended, a)
        captions = [t.get_text() for t in ax.texts]
        assert sum(c.startswith("paper ") for c in captions) == 2


def _failing_figure():
    raise RuntimeError("figure 2 cannot be drawn")


def test_figures_drawn_in_processes_equal_those_drawn_here(selection, paper, tmp_path) -> None:
    from functools import partial

    from dualarm_opt.figure_pool import FigureJob, save_figures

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
