"""Units per joint and per actuator kind (issue 36, item 5).

The Stewart platform's legs are prismatic (N, m/s, mm for their joint values)
and its universal and spherical joints revolute (N m, rad/s, rad): its
statics, dynamics and selection label each actuator in its own unit, a
scheme's figures are taken over one kind of actuator at a time (a mixed
scheme's peak torque is not the largest of its torques and forces), and the
values do not depend on the unit of length a mechanism is given in (a
mechanism file in metres, with a URDF leg, against the built-in in mm).
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from reference_model import stewart_closed_configuration
from scipy.spatial.transform import Rotation

from dualarm_opt import get_mechanism, select_scheme
from dualarm_opt.exceptions import InvalidParameterError
from dualarm_opt.figures.dynamics import plot_torque_speed
from dualarm_opt.figures.selection import plot_pareto
from dualarm_opt.mechanism import get_study_defaults, load_mechanism
from dualarm_opt.mechanism.builtins.stewart import (
    ANGLE_LIMIT_RAD,
    CYLINDER_LENGTH_MM,
    CYLINDER_MASS_KG,
    CYLINDER_RADIUS_MM,
    ROD_LENGTH_MM,
    ROD_MASS_KG,
    ROD_RADIUS_MM,
    leg_cylinder,
)
from dualarm_opt.physics.dynamics import ChainDynamics
from dualarm_opt.physics.motion import joint_motion
from dualarm_opt.physics.statics import Payload, path_statics, scheme_statics
from dualarm_opt.report.dynamics import dynamics_json, dynamics_text
from dualarm_opt.report.selection import criteria_json, criteria_text, selection_json
from dualarm_opt.report.statics import statics_json, statics_text
from dualarm_opt.schemes import InputScheme, enumerate_schemes, scheme_for
from dualarm_opt.selection import evaluate_criteria
from dualarm_opt.trajectory import get_trajectory
from dualarm_opt.units import MM_PER_M

PAYLOAD = Payload(mass_kg=50.0, com_mm=(30.0, -20.0, 10.0))
#: The six legs of the Stewart platform (its prismatic joints), 1-based.
LEGS = tuple(6 * k + 3 for k in range(6))
#: Three legs and three universal joints: actuators of both kinds.
MIXED = (3, 9, 15, 20, 26, 32)


@pytest.fixture(scope="module")
def stewart_path():
    """The Stewart platform, its lift and the closed joint path along it."""
    stewart = get_mechanism("stewart")
    trajectory = get_trajectory("stewart-lift")
    q = np.array([stewart_closed_configuration(stewart, c, r)
                  for c, r in zip(trajectory.centres_mm, trajectory.rotations, strict=True)])
    return stewart, trajectory, q


def _revolute_scheme(stewart) -> InputScheme:
    """A valid scheme of the Stewart platform at home that actuates revolute joints only."""
    balanced = enumerate_schemes(stewart, stewart.home_configuration).balanced
    return next(s for s in balanced if not stewart.prismatic[list(s.positions)].any())


def test_a_mixed_scheme_takes_each_figure_over_one_kind(stewart_path) -> None:
    """Its peak torque is over its revolute actuators [N m], its peak force over its legs [N]."""
    stewart, trajectory, q = stewart_path
    legs, mixed = scheme_for(stewart, LEGS), scheme_for(stewart, MIXED)
    for result in path_statics(stewart, [legs, mixed], q, trajectory, PAYLOAD):
        prismatic = stewart.prismatic[list(result.scheme.positions)]
        np.testing.assert_array_equal(result.kinds, prismatic)
        loads, speeds = np.abs(result.torques), np.abs(result.speeds)
        assert result.peak_force == loads[:, prismatic].max()
        assert result.peak_linear_speed == speeds[:, prismatic].max()
        assert result.rms_force == pytest.approx(np.sqrt(np.mean(loads[:, prismatic] ** 2)))
        if prismatic.all():  # nothing revolute to size
            assert result.peak_torque == result.rms_torque == result.peak_speed == 0.0
        else:
            assert result.peak_torque == loads[:, ~prismatic].max()
            assert result.peak_speed == speeds[:, ~prismatic].max()
            # The largest number across N m and N is neither figure.
            assert loads.max() == result.peak_torque > result.peak_force
    chain = ChainDynamics(stewart)
    for result in chain.scheme_dynamics([legs, mixed], q, trajectory.times_s, PAYLOAD):
        prismatic = stewart.prismatic[list(result.scheme.positions)]
        assert result.peak_force == np.abs(result.torques[:, prismatic]).max()
        assert result.rms_force == result.rms_torques[prismatic].max()
        expected = np.abs(result.torques[:, ~prismatic]).max() if (~prismatic).any() else 0.0
        assert result.peak_torque == expected


def test_a_singular_scheme_is_unbounded_in_both_kinds(stewart_path) -> None:
    """A scheme with infinite loads ranks last on the torque even without a revolute actuator."""
    stewart, _, q = stewart_path
    legs = scheme_for(stewart, LEGS)
    centres, rotations = stewart.platform_poses(q[:1])
    (result,) = scheme_statics(stewart, [legs], q[:1], centres[:, 0], rotations[:, 0], PAYLOAD,
                               rtol=1.0)  # every scheme singular under this tolerance
    assert result.peak_force == result.peak_torque == np.inf


def test_the_stewart_statics_labels_its_legs_in_newtons(stewart_path) -> None:
    stewart, _, q = stewart_path
    schemes = [scheme_for(stewart, LEGS), scheme_for(stewart, MIXED), _revolute_scheme(stewart)]
    centres, rotations = stewart.platform_poses(q[:1])
    statics = scheme_statics(stewart, schemes, q[:1], centres[:, 0], rotations[:, 0], PAYLOAD)
    report = statics_json(stewart, statics)
    assert report[0]["torque_units"] == ["N"] * 6
    assert report[1]["torque_units"] == ["N"] * 3 + ["N m"] * 3
    assert report[2]["torque_units"] == ["N m"] * 6
    text = statics_text(stewart, "point 0", centres[0, 0], PAYLOAD, schemes, statics, top=3)
    assert "peak torque [N m]" in text and "peak force [N]" in text
    assert "peak |load|" not in text and "each relative to its largest" in text
    # The paper robot's table is as it was: all its actuators are revolute.
    paper = get_mechanism("paper")
    home = paper.configuration("paper-initial")
    centres, rotations = paper.platform_poses(home[None])
    schemes = enumerate_schemes(paper, home).candidates[:3]
    statics = scheme_statics(paper, schemes, home[None], centres[:, 0], rotations[:, 0], PAYLOAD)
    text = statics_text(paper, "home", centres[0, 0], PAYLOAD, schemes, statics, top=2)
    assert "peak |load|" in text and "peak force" not in text


def test_the_stewart_dynamics_labels_its_legs_in_newtons_and_metres_per_second(
        stewart_path) -> None:
    stewart, trajectory, q = stewart_path
    schemes = [scheme_for(stewart, LEGS), scheme_for(stewart, MIXED)]
    results = ChainDynamics(stewart).scheme_dynamics(schemes, q, trajectory.times_s, PAYLOAD)
    report = json.loads(json.dumps(dynamics_json(stewart, "stewart-lift", "exact", results)))
    legs, mixed = report["schemes"]
    assert all(set(a) == {"joint", "name", "peak_force", "rms_force", "peak_linear_speed",
                          "peak_power"} for a in legs["actuators"])
    assert [("peak_torque" in a, "peak_force" in a) for a in mixed["actuators"]] == (
        [(False, True)] * 3 + [(True, False)] * 3)
    assert legs["peak_torque"] == 0.0 and legs["peak_force"] == pytest.approx(
        results[0].peak_force)
    assert mixed["peak_torque"] == pytest.approx(results[1].peak_torque)
    assert mixed["peak_force"] == pytest.approx(results[1].peak_force)
    text = dynamics_text(stewart, "stewart-lift", "exact", results)
    assert "peak [N m]" in text and "peak [N]" in text and "RMS [N]" in text
    block = text[text.index("Per actuator"):].splitlines()
    assert block[3].count(" N") == 6 and block[4].count(" N") == 3  # the legs' cells
    figure = plot_torque_speed(stewart, results[1])
    labels = [(ax.get_ylabel(), ax.get_xlabel()) for ax in figure.axes if ax.get_visible()]
    assert labels == [("force [N]", "speed [m/s]")] * 3 + [("force [N m]", "speed [rad/s]")] * 3


def test_a_leg_speed_is_the_rate_of_its_length_in_metres_per_second(stewart_path) -> None:
    """Independent of the library's kinematics: the distance of each leg's two end points."""
    stewart, trajectory, q = stewart_path
    (legs,) = path_statics(stewart, [scheme_for(stewart, LEGS)], q, trajectory, PAYLOAD)
    lengths_m = np.array([[np.linalg.norm(c + limb.grasp[:3, 3] - limb.base[:3, 3])
                           for limb in stewart.limbs]
                          for c in trajectory.centres_mm]) / MM_PER_M
    np.testing.assert_allclose(legs.speeds, np.gradient(lengths_m, trajectory.times_s, axis=0),
                               rtol=1e-9, atol=1e-12)
    # Their acceleration variances are those of the lengths in mm, mm^2/s^4.
    variances = joint_motion(q, trajectory).acceleration_variance[list(legs.scheme.positions)]
    expected = joint_motion(lengths_m * MM_PER_M, trajectory).acceleration_variance
    np.testing.assert_allclose(variances, expected, rtol=1e-6, atol=1e-12 * expected.max())


def _urdf(length_mm: float, stroke: float) -> str:
    """One Stewart leg (UPS) as URDF, in metres, with the built-in's mass model."""
    def inertial(body) -> str:
        (ixx, _, _), (_, iyy, _), (_, _, izz) = body.inertia_kg_m2
        z = body.com_mm[2] / MM_PER_M
        return (f'<inertial><origin xyz="0 0 {z!r}" rpy="0 0 0"/><mass value="{body.mass_kg!r}"/>'
                f'<inertia ixx="{ixx!r}" ixy="0" ixz="0" iyy="{iyy!r}" iyz="0" izz="{izz!r}"/>'
                "</inertial>")

    cylinder = leg_cylinder(CYLINDER_MASS_KG, CYLINDER_LENGTH_MM, CYLINDER_RADIUS_MM,
                            CYLINDER_LENGTH_MM / 2)
    rod = leg_cylinder(ROD_MASS_KG, ROD_LENGTH_MM, ROD_RADIUS_MM, -ROD_LENGTH_MM / 2)
    links = {"base": "", "cross": "", "cylinder": inertial(cylinder), "rod": inertial(rod),
             "ball1": "", "ball2": "", "tip": ""}
    a = ANGLE_LIMIT_RAD
    lo, hi = (1 - stroke) * length_mm / MM_PER_M, (1 + stroke) * length_mm / MM_PER_M
    joints = [("u_x", "revolute", "base", "cross", "1 0 0", -a, a),
              ("u_y", "revolute", "cross", "cylinder", "0 1 0", -a, a),
              ("leg", "prismatic", "cylinder", "rod", "0 0 1", lo, hi),
              ("s_x", "revolute", "rod", "ball1", "1 0 0", -a, a),
              ("s_y", "revolute", "ball1", "ball2", "0 1 0", -a, a),
              ("s_z", "revolute", "ball2", "tip", "0 0 1", -a, a)]
    body = "".join(f'<link name="{name}">{inner}</link>' for name, inner in links.items())
    body += "".join(
        f'<joint name="{n}" type="{kind}"><parent link="{p}"/><child link="{c}"/>'
        f'<origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="{axis}"/>'
        f'<limit lower="{low!r}" upper="{high!r}" effort="0" velocity="0"/></joint>'
        for n, kind, p, c, axis, low, high in joints)
    return f'<?xml version="1.0"?><robot name="ups_leg">{body}</robot>'


def _stewart_file(folder, stewart) -> str:
    """The built-in Stewart platform as a mechanism file in metres (its legs from one URDF)."""
    length = float(stewart.limbs[0].home[2])
    (folder / "leg.urdf").write_text(_urdf(length, 0.4))

    def pose(transform: np.ndarray) -> str:
        xyz = [float(v) / MM_PER_M for v in transform[:3, 3]]
        rpy = Rotation.from_matrix(transform[:3, :3]).as_euler("xyz")  # fixed axes, as URDF
        return str(xyz), str([float(v) for v in rpy])

    limbs = []
    for limb in stewart.limbs:
        (base_xyz, base_rpy), (grasp_xyz, grasp_rpy) = pose(limb.base), pose(limb.grasp)
        home = [float(v) for v in limb.home]
        home[2] /= MM_PER_M  # a prismatic joint's home in metres
        limbs.append(f'[[limbs]]\nname = "{limb.name}"\nurdf = "leg.urdf"\nbase_link = "base"\n'
                     f'tip_link = "tip"\nbase_xyz = {base_xyz}\nbase_rpy = {base_rpy}\n'
                     f"grasp_xyz = {grasp_xyz}\ngrasp_rpy = {grasp_rpy}\nhome = {home}\n")
    path = folder / "stewart.toml"
    path.write_text('name = "stewart-in-metres"\n\n' + "\n".join(limbs)
                    + "\n[selection]\nper_limb = 1\n")
    return str(path)


def test_the_same_platform_in_metres_has_the_same_newtons(tmp_path, stewart_path) -> None:
    """A mechanism file in metres and the built-in in mm: equal forces [N] and speeds [m/s]."""
    stewart, trajectory, q = stewart_path
    in_metres = load_mechanism(_stewart_file(tmp_path, stewart))
    assert in_metres.joint_units == stewart.joint_units == ("rad", "rad", "mm", "rad", "rad",
                                                            "rad") * 6
    for a, b in zip(in_metres.limbs, stewart.limbs, strict=True):
        np.testing.assert_allclose(a.base, b.base, atol=1e-9)
        np.testing.assert_allclose(a.grasp, b.grasp, atol=1e-9)
        np.testing.assert_allclose(a.lower_limits, b.lower_limits, rtol=1e-12)
    schemes = [[*LEGS], [*MIXED]]
    figures = []
    for mechanism in (stewart, in_metres):
        chosen = [scheme_for(mechanism, s) for s in schemes]
        statics = path_statics(mechanism, chosen, q, trajectory, PAYLOAD)
        dynamics = ChainDynamics(mechanism).scheme_dynamics(chosen, q, trajectory.times_s,
                                                            PAYLOAD)
        figures.append([np.array([s.torques for s in statics]),
                        np.array([s.speeds for s in statics]),
                        np.array([d.torques for d in dynamics]),
                        np.array([d.speeds for d in dynamics]),
                        np.array([[s.peak_torque, s.peak_force, d.peak_torque, d.peak_force]
                                  for s, d in zip(statics, dynamics, strict=True)])])
    for built_in, from_file in zip(*figures, strict=True):
        np.testing.assert_allclose(from_file, built_in, rtol=1e-8, atol=1e-9)
    assert figures[0][4][0, 0] == 0.0 and figures[0][4][0, 1] > 100.0  # the legs: N only


@pytest.fixture(scope="module")
def stewart_selection(stewart_path):
    """A selection of the Stewart platform among three schemes: legs, mixed, revolute."""
    stewart, trajectory, _ = stewart_path
    candidates = (scheme_for(stewart, LEGS), scheme_for(stewart, MIXED),
                  _revolute_scheme(stewart))
    criteria = ("q_paper", "peak_torque", "peak_force", "peak_speed", "peak_linear_speed")
    result = select_scheme(stewart, trajectory, solvers=("exact",), candidates=candidates,
                           criteria=criteria, payload=PAYLOAD)
    return stewart, result


def test_the_stewart_selection_labels_each_criterion_in_its_unit(stewart_selection) -> None:
    stewart, result = stewart_selection
    criteria = result.selections["exact"].criteria
    report = criteria_json(criteria, stewart)
    assert report["units"] == {"q_paper": "rad^2/s^4 + mm^2/s^4", "peak_torque": "N m",
                               "peak_force": "N", "peak_speed": "rad/s",
                               "peak_linear_speed": "m/s"}
    legs, mixed, revolute = (report["candidates"][k]["values"] for k in range(3))
    assert legs["peak_torque"] == 0.0 and legs["peak_speed"] == 0.0 and legs["peak_force"] > 0
    assert revolute["peak_force"] == 0.0 and revolute["peak_linear_speed"] == 0.0
    assert mixed["peak_torque"] > 0 and mixed["peak_force"] > 0
    text = criteria_text(criteria, "exact")
    assert "peak_force [N]" in text and "peak_linear_speed [m/s]" in text
    assert "q_paper [rad^2/s^4 + mm^2/s^4]" in text
    # Q per kind: the legs' variances in mm^2/s^4, the revolute joints' in rad^2/s^4.
    run = result.selections["exact"]
    for scheme, entry in zip(result.candidates, selection_json(result, stewart)["candidates"],
                             strict=True):
        q = entry["solvers"]["exact"]
        assert q["Q"] == run.score_of(scheme).q_index
        assert q["Q"] == pytest.approx(q["Q_rad2_s4"] + q["Q_mm2_s4"], rel=1e-12)
        prismatic = stewart.prismatic[list(scheme.positions)]
        variances = run.variances[list(scheme.positions)]
        assert q["Q_mm2_s4"] == pytest.approx(variances[prismatic].sum(), rel=1e-12)
    assert result.q_unit == "rad^2/s^4 + mm^2/s^4"
    figure = plot_pareto(criteria, [("peak_torque", "peak_force")])
    assert figure.axes[0].get_xlabel().startswith("Peak actuator torque [N m]")
    assert figure.axes[0].get_ylabel().startswith("Peak actuator force [N]")


def test_a_criterion_of_one_kind_needs_its_counterpart(stewart_path) -> None:
    stewart, trajectory, _ = stewart_path
    candidates = (scheme_for(stewart, LEGS), scheme_for(stewart, MIXED))
    with pytest.raises(InvalidParameterError, match="add 'peak_force' \\[N\\]"):
        select_scheme(stewart, trajectory, solvers=("exact",), candidates=candidates,
                      criteria=("peak_torque",), payload=PAYLOAD)
    with pytest.raises(InvalidParameterError, match="add 'dyn_rms_torque' \\[N m\\]"):
        select_scheme(stewart, trajectory, solvers=("exact",), candidates=candidates,
                      criteria=("dyn_rms_force",), payload=PAYLOAD)
    paper = get_mechanism("paper")
    with pytest.raises(InvalidParameterError,
                       match="'peak_force' \\[N\\] is one of prismatic actuators, and the "
                             "candidates of paper have none: use 'peak_torque'"):
        select_scheme(paper, get_trajectory("z0"), solvers=("exact",),
                      criteria=("peak_force",), payload=PAYLOAD,
                      study_defaults=get_study_defaults("paper"))


def test_the_unit_of_q_follows_the_candidates(stewart_path) -> None:
    """rad^2/s^4 where every actuator is revolute (the paper's), mm^2/s^4 added with legs."""
    stewart, _, _ = stewart_path
    paper = get_mechanism("paper")
    candidates = enumerate_schemes(paper, paper.configuration("paper-initial")).candidates[:3]
    result = evaluate_criteria(candidates, ("q_paper",), [1.0, 2.0, 3.0],
                               joint_units=paper.joint_units)
    assert result.unit("q_paper") == "rad^2/s^4" and result.units == {"q_paper": "rad^2/s^4"}
    revolute = _revolute_scheme(stewart)
    for schemes, unit in (([revolute], "rad^2/s^4"),
                          ([revolute, scheme_for(stewart, LEGS)], "rad^2/s^4 + mm^2/s^4")):
        result = evaluate_criteria(schemes, ("q_paper",), [1.0] * len(schemes),
                                   joint_units=stewart.joint_units)
        assert result.unit("q_paper") == unit
