"""The robot drawn: what the picture shows equals the kinematics, and the motors marked.

The joints' positions are compared with Pinocchio's joint placements of the same
URDF (test-only); the marked joints with the scheme; the files with what was asked.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from dualarm_opt.cli import main
from dualarm_opt.figures.robot import plot_robot, robot_drawing
from dualarm_opt.home.assembly import assemble
from dualarm_opt.mechanism import get_mechanism
from dualarm_opt.mechanism.tree import limbs_tree, load_tree

reference = pytest.importorskip("reference_closed_loop")
pin = pytest.importorskip("pinocchio")

DATA = Path(__file__).parent / "data" / "gepetto"


def test_the_joints_drawn_are_where_pinocchio_places_them() -> None:
    tree = load_tree(DATA / "cassie_like")
    q = assemble(tree).configuration
    drawing = robot_drawing(tree, q, tree.motors, tree.motors)
    robot = reference.load_pinocchio(DATA / "cassie_like")
    model, data = robot.model, robot.model.createData()
    q_pin = np.zeros(model.nq)
    for name, value in zip(tree.joint_names, q, strict=True):
        q_pin[model.idx_qs[model.getJointId(name)]] = value
    pin.forwardKinematics(model, data, q_pin)
    expected = np.array([data.oMi[model.getJointId(n)].translation for n in tree.joint_names])
    assert np.abs(drawing.joints - 1000.0 * expected).max() < 1e-9  # mm
    ends = {tuple(np.round(p, 9)) for p in drawing.segments[:, 1]}
    assert all(tuple(np.round(p, 9)) in ends for p in drawing.joints
               if np.linalg.norm(p) > 0)  # every joint ends a drawn link


def test_the_marked_joints_are_exactly_the_schemes() -> None:
    paper = get_mechanism("paper")
    tree = limbs_tree(paper)
    scheme = (1, 2, 3, 6, 7, 8, 9, 10)  # Table 2's best, 0-based
    drawing = robot_drawing(tree, paper.home_configuration, scheme)
    fig = plot_robot(drawing, "paper")
    ax = fig.axes[0]
    marked = [c for c in ax.collections if c.get_label() == "motors of the scheme"]
    assert len(marked) == 1
    x, y, z = marked[0]._offsets3d
    assert np.allclose(np.c_[x, y, z], drawing.joints[list(scheme)])
    links = [line for line in ax.lines if line.get_linewidth() == 1.6]
    assert len(links) == len(drawing.segments)
    for line, (start, end) in zip(links, drawing.segments, strict=True):
        xs, ys, zs = line.get_data_3d()
        assert np.allclose(np.c_[xs, ys, zs], [start, end])


def test_draw_writes_the_picture_the_strip_and_the_animation(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from PIL import Image

    out, strip, gif = tmp_path / "leg.png", tmp_path / "strip.png", tmp_path / "leg.gif"
    assert main(["draw", "--mechanism", str(DATA / "5bar_linkage_iso3d"), "--out", str(out),
                 "--trajectory", "line:10,0,-5,6", "--strip", str(strip), "--gif",
                 str(gif)]) == 0
    assert "6 poses" in capsys.readouterr().out
    assert Image.open(out).format == "PNG" and Image.open(strip).format == "PNG"
    assert Image.open(gif).n_frames == 6
    assert main(["draw", "--mechanism", "paper", "--out", str(out)]) == 2  # exists already
    assert main(["draw", "--mechanism", "paper", "--out", str(tmp_path / "p.png"), "--gif",
                 str(tmp_path / "p.gif")]) == 2  # no trajectory to animate
    err = capsys.readouterr().err
    assert err.count("\n") == 2 and "--trajectory" in err
    assert not (tmp_path / "p.png").exists()


@pytest.mark.parametrize(("n_points", "count"), [(6, 30), (91, 30), (91, 5), (2, 5)])
def test_the_frames_spread_evenly_and_keep_both_ends(n_points: int, count: int) -> None:
    from dualarm_opt.figures.robot import evenly_picked

    picks = evenly_picked(n_points, count)
    assert picks[0] == 0 and picks[-1] == n_points - 1
    assert len(picks) == min(n_points, count) and picks == sorted(set(picks))
    steps = np.diff(picks)
    assert steps.max() - steps.min() <= 1  # even spacing, to the rounding
