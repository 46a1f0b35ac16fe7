"""The robot drawn: what the picture shows equals the kinematics, and the motors marked.

The joints' positions are compared with Pinocchio's joint placements of the same
URDF (test-only); the marked joints with the scheme; the files with what was asked.
"""

from __future__ import annotations

import re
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


def test_the_meshes_drawn_are_where_pinocchio_places_the_visuals() -> None:
    """The Delta's nine visual meshes at an assembled pose: each triangle where Pinocchio's
    visual model places the same mesh file (its oMg), to 1e-9 mm."""
    import trimesh

    from dualarm_opt.mechanism.visuals import Visuals, load_visuals

    folder = DATA / "robot_delta"
    tree = load_tree(folder)
    q = assemble(tree).configuration
    visuals = load_visuals(folder / "robot.urdf")
    assert len(visuals.meshes) == 9 and not visuals.missing
    model, _, visual_model = pin.buildModelsFromUrdf(str(folder / "robot.urdf"),
                                                     package_dirs=[str(folder)])
    data, visual_data = model.createData(), visual_model.createData()
    q_pin = pin.neutral(model)
    for name, value in zip(tree.joint_names, q, strict=True):
        q_pin[model.idx_qs[model.getJointId(name)]] = value
    pin.forwardKinematics(model, data, q_pin)
    pin.updateGeometryPlacements(model, data, visual_model, visual_data)
    by_file = {Path(g.meshPath).name: visual_data.oMg[i]
               for i, g in enumerate(visual_model.geometryObjects)}
    for mesh in visuals.meshes:
        placement = by_file[mesh.file.name]
        raw = np.asarray(trimesh.load(str(mesh.file), force="mesh").triangles)  # [m]
        expected = 1000.0 * (raw @ placement.rotation.T + placement.translation)
        drawn = robot_drawing(tree, q, visuals=Visuals((mesh,), ())).meshes
        assert drawn.shape == expected.shape
        assert np.abs(drawn - expected).max() < 1e-9
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    fig = plot_robot(robot_drawing(tree, q, tree.motors, visuals=visuals), "delta")
    FigureCanvasAgg(fig).draw()  # the 3D polygons are projected when drawn
    assert sum(len(c.get_paths()) for c in fig.axes[0].collections
               if type(c).__name__ == "Poly3DCollection") == sum(
        len(m.triangles_mm) for m in visuals.meshes)


@pytest.mark.parametrize(("filename", "expected"), [
    ("package:///rod1.stl", "F/rod1.stl"), ("package://robot_delta/meshes/a.stl", "F/meshes/a.stl"),
    ("file:///abs/a.stl", "/abs/a.stl"), ("meshes/a.stl", "F/meshes/a.stl"),
    ("/abs/b.stl", "/abs/b.stl")])
def test_mesh_files_are_found_as_urdf_tools_find_them(filename: str, expected: str) -> None:
    from dualarm_opt.mechanism.visuals import mesh_path

    assert mesh_path(filename, Path("F")) == Path(expected)


def test_missing_meshes_are_listed_and_the_links_drawn_anyway(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from dualarm_opt.mechanism.visuals import load_visuals

    visuals = load_visuals(DATA / "cassie_like" / "robot.urdf")
    assert not visuals.meshes and len(visuals.missing) == 12  # the URDF's 12 visuals
    assert main(["draw", "--mechanism", str(DATA / "cassie_like"), "--out",
                 str(tmp_path / "leg.png")]) == 0
    assert "0 visual meshes drawn, 12 not found or unreadable" in capsys.readouterr().out
    assert main(["draw", "--mechanism", str(DATA / "cassie_like"), "--out",
                 str(tmp_path / "bare.png"), "--no-meshes"]) == 0
    assert "visual meshes" not in capsys.readouterr().out


def test_a_limbs_mechanisms_meshes_are_where_pinocchio_places_each_limbs_visuals(
        tmp_path: Path) -> None:
    """Two Pandas of a mechanism file whose URDF gives every link a visual mesh (an asymmetric
    cone, moved, turned and scaled, each link's scale its own): each mesh drawn where
    Pinocchio's visual model of that URDF places it (and scales it) at the limb's joint
    values, moved to the limb's base (the left one turned), to 1e-9 mm. The right limb ends
    at panda_link7, so panda_link8's mesh is drawn on the left limb only."""
    import trimesh

    from dualarm_opt.mechanism import load_mechanism
    from dualarm_opt.mechanism.visuals import mechanism_visuals

    source = Path(__file__).parents[1] / "dualarm_opt" / "data"
    folder = tmp_path / "panda"
    (folder / "meshes").mkdir(parents=True)
    trimesh.creation.cone(0.05, 0.12, sections=7).export(folder / "meshes" / "part.stl")
    visual = ('<visual><origin xyz="0.01 0.02 -0.03" rpy="0.1 0.2 0.3"/><geometry><mesh '
              'filename="package://panda/meshes/part.stl" scale="0.5 1 {}"/></geometry></visual>')
    urdf = re.sub(r"<visual>.*?</visual>", "", (source / "panda_arm.urdf").read_text(), flags=re.S)
    urdf = urdf.replace('<link name="panda_link8"/>', '<link name="panda_link8"></link>')
    for k in range(9):
        urdf = urdf.replace(f'<link name="panda_link{k}">',
                            f'<link name="panda_link{k}">{visual.format(1 + k / 4)}')
    (folder / "robot.urdf").write_text(urdf)
    spec = (source / "dual_panda.toml").read_text().replace('"panda_arm.urdf"', '"robot.urdf"')
    spec = spec.replace("base_rpy = [0.0, 0.0, 0.0]", "base_rpy = [0.1, -0.2, 0.3]", 1)
    (folder / "m.toml").write_text(spec.replace('tip_link = "panda_link8"\nbase_xyz = [0.0, -0.35',
                                                'tip_link = "panda_link7"\nbase_xyz = [0.0, -0.35'))
    mechanism = load_mechanism(folder / "m.toml")
    tree = limbs_tree(mechanism)
    visuals = mechanism_visuals(tree.visuals)
    assert visuals is not None and not visuals.missing
    assert sorted(m.link for m in visuals.meshes) == sorted(
        ["left/base_link", *(f"left/panda_joint{k}" for k in range(1, 9)),
         "right/base_link", *(f"right/panda_joint{k}" for k in range(1, 8))])
    q = mechanism.home_configuration
    drawn = robot_drawing(tree, q, visuals=visuals).meshes.reshape(len(visuals.meshes), -1, 3, 3)
    model, _, visual_model = pin.buildModelsFromUrdf(str(folder / "robot.urdf"),
                                                     package_dirs=[str(tmp_path)])
    raw = np.asarray(trimesh.load(str(folder / "meshes" / "part.stl"), force="mesh").triangles)
    columns = 0
    for limb in mechanism.limbs:
        data, visual_data = model.createData(), visual_model.createData()
        q_limb = q[columns:columns + limb.n_independent]
        columns += limb.n_independent
        pin.forwardKinematics(model, data, q_limb)
        pin.updateGeometryPlacements(model, data, visual_model, visual_data)
        frame = {model.frames[g.parentFrame].name: (visual_data.oMg[i].homogeneous, g.meshScale)
                 for i, g in enumerate(visual_model.geometryObjects)}
        links = dict(limb.visuals.links)
        for mesh, triangles in zip(visuals.meshes, drawn, strict=True):
            urdf_link = next((u for u, n in links.items() if f"{limb.name}/{n}" == mesh.link), None)
            if urdf_link is None:
                continue
            placement, scale = frame[urdf_link]
            placement = limb.base @ np.diag([1000.0, 1000.0, 1000.0, 1.0]) @ placement
            expected = (raw * scale) @ placement[:3, :3].T + placement[:3, 3]
            assert np.abs(triangles - expected).max() < 1e-9
