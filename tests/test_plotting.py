"""Figures: the content a reader relies on is there (views, scales, labels, marks)."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.container import ErrorbarContainer
from mpl_toolkits.mplot3d import Axes3D

from dualarm_opt.metrics import joint_motion
from dualarm_opt.paper import PAPER_TABLE1
from dualarm_opt.plotting import (
    joint_label,
    plot_joint_motion,
    plot_planned_vs_solved,
    plot_robot,
    plot_scheme_indices,
)
from dualarm_opt.screws import InputScheme
from dualarm_opt.selection import select_scheme
from dualarm_opt.trajectory import from_poses, paper_trajectory


@pytest.fixture(scope="module")
def selection(robot):
    short = from_poses(paper_trajectory("z1000").centres_mm[:10])
    return select_scheme(robot, short, ("pso", "ipopt"), seeds=(0, 1), workers=1,
                         solver_options={"pso": {"n_particles": 30, "iterations": 10,
                                                 "position_tol_mm": 5000.0}})


def test_joint_labels() -> None:
    assert [joint_label(j) for j in (1, 7, 8, 14)] == ["1 (S11)", "7 (S17)", "8 (S21)",
                                                       "14 (S27)"]


def test_fig4_has_top_and_side_views_and_a_symlog_error_axis(robot, selection) -> None:
    fig = plot_planned_vs_solved(robot, {n: s.ik for n, s in selection.selections.items()})
    top, side, err = fig.axes
    assert side.get_ylabel() == "Z [mm]" and top.get_ylabel() == "Y [mm]"
    assert err.get_yscale() == "symlog"
    planned = next(line for line in top.get_lines() if line.get_label() == "planned")
    assert planned.get_zorder() > max(line.get_zorder() for line in top.get_lines()
                                      if line is not planned)  # drawn on top
    ipopt = next(line for line in err.get_lines() if line.get_label().startswith("ipopt: worst"))
    assert np.all(ipopt.get_ydata() >= 0)  # not clipped to a floor


def test_joint_motion_shows_angles_arm_2_numbers_and_actuated_joints(selection) -> None:
    ik = selection.selections["ipopt"].ik
    scheme = InputScheme((1, 2, 3, 4, 9, 10, 11, 14), 48)
    fig = plot_joint_motion(joint_motion(ik.q_rad, ik.trajectory), 2, "arm 2", scheme)
    assert [ax.get_ylabel().split(" [")[0] for ax in fig.axes] == [
        "joint angle", "joint velocity", "joint acceleration"]
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert labels[0] == "8 (S21)" and labels[1] == "9 (S22), actuated"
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


def test_robot_picture_draws_both_arms_at_three_points(robot, selection) -> None:
    fig = plot_robot(robot, selection.selections["ipopt"].ik)
    ax = fig.axes[0]
    assert isinstance(ax, Axes3D)
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert sum(text.startswith("point ") for text in legend) == 3


def test_link_points_end_at_the_grasp_points(robot, random_configurations) -> None:
    for q in random_configurations:
        points = robot.link_points(q)
        grasp, _ = robot.tool_poses(q)
        np.testing.assert_allclose(points[:, -1], grasp, atol=1e-9)
        np.testing.assert_allclose(points[:, 0], robot.base_positions_mm)
        links = np.linalg.norm(np.diff(points, axis=1), axis=2)
        np.testing.assert_allclose(links[:, :3], robot.parameters.l1_mm)
