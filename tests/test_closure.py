"""The closure object: its position residual, its velocity form K and its measured gaps agree."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
from scipy.linalg import null_space
from scipy.spatial.transform import Rotation

from dualarm_opt.exceptions import InvalidInputError
from dualarm_opt.mechanism import get_mechanism
from dualarm_opt.mechanism.closure import closure_gaps
from dualarm_opt.schemes import scale_twists
from dualarm_opt.solvers import make_limb_solvers, solve_trajectory
from dualarm_opt.trajectory import get_trajectory


def _closure_residual(mechanism) -> ca.Function:
    """q -> every limb after the first against its grasp of the platform pose limb 1 implies."""
    q = ca.SX.sym("q", mechanism.n_joints)
    tips = [limb.tip_pose(q[cols]) for limb, cols in zip(mechanism.limbs, mechanism.limb_slices,
                                                          strict=True)]
    grasp = mechanism.limbs[0].grasp
    rotation = tips[0][1] @ ca.DM(grasp[:3, :3]).T
    centre = tips[0][0] - rotation @ ca.DM(grasp[:3, 3])
    residual = ca.vertcat(*[mechanism.closure.grasp_residual(i, *tips[i], centre, rotation)
                            for i in range(1, len(mechanism.limbs))])
    return ca.Function("c", [q], [residual, ca.jacobian(residual, q)])


@pytest.mark.parametrize(("name", "trajectory"), [("paper", "z0"), ("dual-panda", "panda-arc"),
                                                  ("stewart", "stewart-lift")])
def test_the_residual_vanishes_where_the_chain_closes_and_k_is_its_jacobian(name,
                                                                            trajectory) -> None:
    """At a closed configuration K qdot = 0 and dc/dq qdot = 0 have the same solutions."""
    mechanism = get_mechanism(name)
    q = solve_trajectory(make_limb_solvers("exact", mechanism),
                         get_trajectory(trajectory)).q[-1]
    residual, jacobian = (np.asarray(a) for a in _closure_residual(mechanism)(q))
    assert residual.shape == (mechanism.closure.n_constraints, 1)
    assert np.abs(residual).max() < 1e-9
    k = mechanism.closure.matrix(mechanism.twists_many(q[None]))[0]
    scaled = scale_twists(k, mechanism.characteristic_length_mm, mechanism.prismatic)
    units = np.where(mechanism.prismatic, mechanism.characteristic_length_mm, 1.0)
    motions = units[:, None] * null_space(scaled, rcond=1e-9)  # joint rates [rad or mm]
    assert motions.shape[1] == np.linalg.matrix_rank(null_space(jacobian, rcond=1e-9))
    assert motions.shape[1] == mechanism.n_joints - np.linalg.matrix_rank(scaled, tol=1e-9)
    assert np.abs(jacobian @ motions).max() < 1e-9 * np.abs(jacobian).max() * np.abs(
        motions).max()
    opened = q.copy()
    opened[mechanism.limb_slices[1].start] += 0.01
    assert np.abs(np.asarray(_closure_residual(mechanism)(opened)[0])).max() > 1e-4


def test_the_symbolic_matrix_equals_the_numeric_one() -> None:
    mechanism = get_mechanism("stewart")
    q = mechanism.home_configuration
    sym = ca.SX.sym("q", mechanism.n_joints)
    columns = ca.horzcat(*[mechanism.twists_function(sym)[:, j]
                           for j in range(mechanism.n_joints)])
    symbolic = mechanism.closure.matrix([columns[:, j] for j in range(mechanism.n_joints)])
    value = np.asarray(ca.Function("k", [sym], [symbolic])(q))
    np.testing.assert_array_equal(value, mechanism.closure.matrix(
        mechanism.twists_many(q[None]))[0])


def test_the_gaps_are_the_distances_and_angles_to_limb_1() -> None:
    rng = np.random.default_rng(0)
    centres = rng.normal(size=(4, 3, 3)) * 100.0
    turns = Rotation.random(12, random_state=rng).as_matrix().reshape(4, 3, 3, 3)
    gaps = closure_gaps(centres, turns)
    for m in range(4):
        for loop in range(2):
            assert gaps.gap_mm[m, loop] == pytest.approx(
                np.linalg.norm(centres[m, loop + 1] - centres[m, 0]), rel=1e-12)
            relative = Rotation.from_matrix(turns[m, 0].T @ turns[m, loop + 1])
            assert gaps.angle_rad[m, loop] == pytest.approx(relative.magnitude(), abs=1e-9)


def test_a_configuration_that_does_not_close_is_refused_with_the_limb_named() -> None:
    mechanism = get_mechanism("dual-panda")
    centre, rotation = mechanism.closure.closed_pose(mechanism.home_configuration)
    centres, rotations = mechanism.platform_poses(mechanism.home_configuration[None])
    np.testing.assert_allclose(centre, centres[0, 1], atol=1e-3)
    np.testing.assert_allclose(rotation, rotations[0, 1], atol=1e-6)
    opened = mechanism.home_configuration.copy()
    opened[mechanism.limb_slices[1].start] += 0.01
    with pytest.raises(InvalidInputError, match=f"limb {mechanism.limbs[1].name!r} puts the "
                                                "platform"):
        mechanism.closure.closed_pose(opened)
