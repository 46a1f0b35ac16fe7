"""The secular test of passive blocks and the path check it screens, against numpy's SVD."""

from __future__ import annotations

import numpy as np
import pytest

from dualarm_opt.mechanism import stewart_mechanism
from dualarm_opt.mechanism.closure import loop_closure
from dualarm_opt.schemes import (
    check_schemes_along,
    conditioning,
    enumerate_schemes,
    mechanism_chain,
    reference_twists,
    scale_twists,
    scheme_for,
    scheme_joint_sets,
)
from dualarm_opt.schemes.secular import (
    CERTIFIED_RTOL,
    exceeds,
    log_volumes,
    rayleigh_bounds,
    secular_factors,
    smallest_singular_values,
)
from dualarm_opt.solvers import make_limb_solvers, solve_trajectory
from dualarm_opt.trajectory import line

ROWS, JOINTS = 12, 16


def _sets(rng: np.random.Generator, m: int) -> tuple[np.ndarray, np.ndarray]:
    """``m`` random (actuated, passive) splits of the JOINTS columns, sorted."""
    order = np.argsort(rng.random((m, JOINTS)), axis=1)
    return np.sort(order[:, ROWS:], axis=1), np.sort(order[:, :ROWS], axis=1)


def _matrix(rng: np.random.Generator) -> np.ndarray:
    """A full-row-rank matrix whose columns 0 and 1 are nearly, and 2 and 3 exactly, parallel.

    So the blocks span regular, near-singular (1e-9) and singular ones.
    """
    k = rng.standard_normal((ROWS, JOINTS)) * np.logspace(0, 2, JOINTS)
    k[:, 1] = k[:, 0] * 1.5 + 1e-9 * rng.standard_normal(ROWS)
    k[:, 3] = -k[:, 2]
    return k


def _svd_minima(k: np.ndarray, passive: np.ndarray) -> np.ndarray:
    return np.linalg.svd(np.moveaxis(k[:, passive], 1, 0), compute_uv=False)[:, -1]


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_smallest_singular_values_are_the_svds(seed) -> None:
    rng = np.random.default_rng(seed)
    k = _matrix(rng)
    actuated, passive = _sets(rng, 3000)
    found = smallest_singular_values(k, secular_factors(k), actuated, passive)
    expected = _svd_minima(k, passive)
    largest = np.linalg.norm(k, 2)
    regular = expected > 1e-6 * largest
    assert 0 < regular.sum() < len(expected)  # both kinds are in the sample
    np.testing.assert_allclose(found.value[regular], expected[regular], rtol=CERTIFIED_RTOL)
    assert np.median(np.abs(found.value[regular] / expected[regular] - 1.0)) < 1e-12
    np.testing.assert_allclose(found.value[~regular], expected[~regular], rtol=0,
                               atol=1e-9 * largest)
    # The vectors are unit, zero at the actuated joints, and give the value (an upper bound).
    np.testing.assert_allclose(np.linalg.norm(found.vector, axis=1), 1.0, rtol=1e-12)
    assert np.all(np.take_along_axis(found.vector, actuated, axis=1) == 0.0)
    images = np.linalg.norm(found.vector @ k.T, axis=1)
    assert np.all(images >= expected * (1.0 - 1e-12) - 1e-13 * largest)
    np.testing.assert_allclose(rayleigh_bounds(secular_factors(k), found.vector), images,
                               rtol=1e-10, atol=1e-13 * largest)


def test_smallest_singular_values_start_from_nearby_vectors() -> None:
    """A guess from a perturbed matrix gives the same values as a cold start."""
    rng = np.random.default_rng(3)
    k = _matrix(rng)
    actuated, passive = _sets(rng, 1000)
    moved = k + 1e-3 * rng.standard_normal(k.shape)
    guess = smallest_singular_values(moved, secular_factors(moved), actuated, passive).vector
    found = smallest_singular_values(k, secular_factors(k), actuated, passive, guess)
    expected = _svd_minima(k, passive)
    regular = expected > 1e-6 * np.linalg.norm(k, 2)
    np.testing.assert_allclose(found.value[regular], expected[regular], rtol=CERTIFIED_RTOL)


def test_exceeds_never_claims_more_than_is_true() -> None:
    rng = np.random.default_rng(4)
    k = _matrix(rng)
    actuated, passive = _sets(rng, 3000)
    factors = secular_factors(k)
    squared = _svd_minima(k, passive) ** 2
    assert not exceeds(factors, actuated, squared * (1.0 + 1e-9)).any()
    assert not exceeds(factors, actuated, np.full(len(squared), factors.sigma[-1] ** 2)).any()
    clear = squared > 1e-6 * factors.largest**2  # conditioning above 1e-3
    assert exceeds(factors, actuated[clear], squared[clear] * (1.0 - 1e-6)).all()


def test_log_volumes_are_the_blocks_squared_volumes() -> None:
    """Exact for regular blocks; -inf or tiny for blocks singular to working precision squared."""
    rng = np.random.default_rng(5)
    k = _matrix(rng)
    actuated, passive = _sets(rng, 500)
    found = log_volumes(secular_factors(k), actuated)
    log_det = np.linalg.slogdet(np.moveaxis(k[:, passive], 1, 0))[1]
    expected = 2.0 * log_det - np.linalg.slogdet(k @ k.T)[1]
    regular = _svd_minima(k, passive) > 1e-6 * np.linalg.norm(k, 2)
    assert 0 < regular.sum() < len(regular)
    np.testing.assert_allclose(found[regular], expected[regular], rtol=0, atol=1e-7)
    assert np.all(found[~regular] < expected[regular].min())


def test_the_stewart_path_check_is_every_blocks_svd() -> None:
    """The screened check finds each scheme's worst point and value as SVDs at every point do."""
    stewart = stewart_mechanism()
    path = line([0.0, 0.0, 600.0], [50.0, 30.0, 640.0], n_points=4, name="short")
    q = solve_trajectory(make_limb_solvers("ipopt", stewart), path).q
    candidates = enumerate_schemes(stewart, stewart.home_configuration).candidates
    picked = np.random.default_rng(6).choice(len(candidates), 3000, replace=False)
    same_joint = [scheme_for(stewart, [6 * leg + j for leg in range(6)]) for j in range(1, 7)]
    schemes = [candidates[i] for i in picked] + same_joint  # three of these are singular
    checks = check_schemes_along(stewart, schemes, q)
    twists = reference_twists(stewart, q)
    k = scale_twists(loop_closure([twists[:, :, c] for c in stewart.limb_slices]),
                     stewart.characteristic_length_mm, stewart.prismatic)
    every = conditioning(k, scheme_joint_sets(stewart, schemes)[1])  # (points, schemes)
    worst = every.min(axis=0)
    found = np.array([c.worst_conditioning for c in checks])
    where = np.array([c.worst_index for c in checks])
    other = np.flatnonzero(where != every.argmin(axis=0))  # only where two points tie
    assert np.all(every[where[other], other] <= worst[other] * (1.0 + 1e-9))
    assert other.size <= 3
    regular = worst > 1e-8
    assert (~regular).sum() == 3
    np.testing.assert_allclose(found[regular], worst[regular], rtol=1e-9)
    assert np.all(found[~regular] < 1e-14)
    assert [c.valid_everywhere for c in checks] == regular.tolist()
    assert len(set(every.argmin(axis=0)[regular])) > 1  # the worst point varies


def test_the_stewart_enumeration_values_are_the_svds() -> None:
    """The enumeration's exact values (by the secular iteration) are every block's SVD."""
    stewart = stewart_mechanism()
    q = stewart.home_configuration
    found = enumerate_schemes(stewart, q)
    schemes = list(found.conditioning)
    assert len(schemes) == found.valid_count
    k = mechanism_chain(stewart, q).scaled_loop_closure_matrix
    expected = conditioning(k[None], scheme_joint_sets(stewart, schemes)[1])[0]
    np.testing.assert_allclose([found.conditioning[s] for s in schemes], expected, rtol=1e-9)
    assert np.all(expected > 1e-8)  # every kept scheme is valid by the SVD too
