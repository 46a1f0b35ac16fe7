"""Scheme ranking, ties, agreement and the seed study."""

from __future__ import annotations

import numpy as np
import pytest

from dualarm_opt.exceptions import IKFailedError
from dualarm_opt.paper.robot import PAPER_DEFAULTS
from dualarm_opt.paper.trajectories import paper_trajectory
from dualarm_opt.schemes import InputScheme
from dualarm_opt.selection import (
    SchemeScore,
    SolverSelection,
    kendall_tau,
    rank_schemes,
    select_scheme,
)
from dualarm_opt.trajectory import from_poses

#: Joints per limb of the paper robot, for the schemes' labels.
PAPER = (7, 7)

A = InputScheme((2, 3, 4, 7, 8, 9, 10, 13), 46, PAPER)
B = InputScheme((2, 3, 4, 6, 8, 9, 10, 14), 46, PAPER)
C = InputScheme((1, 2, 3, 4, 9, 10, 11, 14), 48, PAPER)
D = InputScheme((2, 3, 4, 7, 8, 9, 10, 11), 48, PAPER)


def test_ties_when_schemes_differ_in_equal_variance_joints() -> None:
    variances = np.linspace(1.0, 2.0, 14)
    variances[[5, 6, 12, 13]] = 0.5  # joints 6, 7, 13, 14: equal variance
    scores = rank_schemes(variances, [C, A, B, D])
    by_scheme = {s.scheme: s for s in scores}
    assert by_scheme[A].rank == by_scheme[B].rank
    assert by_scheme[A].tied_with == (B,) and by_scheme[B].tied_with == (A,)
    assert by_scheme[A].tie_group is by_scheme[B].tie_group  # one tuple per group
    ranks = sorted(s.rank for s in scores)
    assert ranks[:2] == [ranks[0]] * 2  # competition ranking: the next rank skips
    assert len({by_scheme[C].rank, by_scheme[D].rank, by_scheme[A].rank}) == 3


def test_no_tie_beyond_tolerance() -> None:
    variances = np.ones(14)
    variances[12] = 1.0 + 1e-3
    scores = rank_schemes(variances, [A, B], rtol=1e-6)
    assert [s.rank for s in scores] == [1, 2]
    assert scores[0].scheme == B
    assert [s.rank for s in rank_schemes(variances, [A, B], rtol=1e-2)] == [1, 1]


def fake_selection(name: str, values: dict[InputScheme, float]) -> SolverSelection:
    """A selection whose Q values are set by hand (distinct values, no ties)."""
    order = sorted(values, key=values.__getitem__)
    scores = tuple(SchemeScore(s, values[s], k + 1, (s,)) for k, s in enumerate(order))
    return SolverSelection(name, 0, scores, np.zeros(14), None)  # type: ignore[arg-type]


def test_agreement_on_constructed_selections() -> None:
    from dualarm_opt.selection import SelectionResult

    def result(*selections: SolverSelection) -> SelectionResult:
        return SelectionResult(None, (A, B, C, D), {s.solver: s for s in selections},  # type: ignore[arg-type]
                               {}, {}, ())

    first = fake_selection("a", {A: 1.0, B: 2.0, C: 3.0, D: 4.0})
    same_best = fake_selection("b", {A: 1.0, B: 9.0, C: 3.0, D: 4.0})
    other_best = fake_selection("c", {A: 5.0, B: 2.0, C: 3.0, D: 4.0})
    assert result(first, same_best).best_agree
    assert not result(first, other_best).best_agree
    # A tie at the top agrees with either of the tied schemes.
    tied = SolverSelection("d", 0, rank_schemes(np.r_[np.ones(12), 0.0, 0.0], [A, B, D]),
                           np.zeros(14), None)  # type: ignore[arg-type]
    assert set(tied.best) == {A, B}
    assert result(first, tied).best_agree and result(other_best, tied).best_agree


def test_kendall_tau_on_constructed_rankings() -> None:
    a = fake_selection("a", {A: 1.0, B: 2.0, C: 3.0, D: 4.0})
    same = fake_selection("b", {A: 10.0, B: 20.0, C: 30.0, D: 40.0})
    reverse = fake_selection("c", {A: 4.0, B: 3.0, C: 2.0, D: 1.0})
    one_swap = fake_selection("d", {A: 2.0, B: 1.0, C: 3.0, D: 4.0})
    assert kendall_tau(a, same) == pytest.approx(1.0)
    assert kendall_tau(a, reverse) == pytest.approx(-1.0)
    assert kendall_tau(a, one_swap) == pytest.approx(4 / 6)  # (5 concordant - 1 discordant) / 6


@pytest.fixture(scope="module")
def selection(paper):
    fast = {"pso": {"n_particles": 40, "iterations": 15, "position_tol_mm": 1e3}}
    return select_scheme(paper, paper_trajectory("z0"), solvers=("pso", "ipopt", "qp"),
                         seeds=(0, 1), solver_options=fast, study_defaults=PAPER_DEFAULTS)


def test_selection_fields(selection) -> None:
    assert set(selection.selections) == {"pso", "ipopt", "qp"}
    assert len(selection.candidates) == 26
    # ipopt and qp solve the same exact problem family: identical best schemes, tau near 1.
    assert set(selection.selections["ipopt"].best) == set(selection.selections["qp"].best)
    assert selection.kendall_tau[("ipopt", "qp")] > 0.9
    bests = [set(s.best) for s in selection.selections.values()]
    assert selection.best_agree == bool(bests[0] & bests[1] & bests[2])
    assert len(selection.path_checks) == 26
    assert all(c.valid_everywhere for c in selection.path_checks) == (
        not selection.singular_candidates)
    study = selection.seed_studies["pso"]
    assert len(study.runs) == 2
    assert sum(study.best_counts.values()) == sum(len(r.best) for r in study.runs)
    assert ("changes between seeds" in study.verdict) == (not study.stable)
    for run in selection.selections.values():  # the default criteria: Q alone, no statics
        assert run.criteria.criteria == ("q_paper",) and run.criteria.statics == ()
        assert run.criteria.best("q_paper") == run.best
        assert run.criteria.recommended in run.best


def test_exact_ik_ties_the_wrist_joints(selection) -> None:
    """Under exact IK t6 and t7 stay constant: schemes differing only there tie."""
    ipopt = selection.selections["ipopt"]
    assert np.all(ipopt.variances[[5, 6, 12, 13]] < 1e-18)
    assert ipopt.score_of(A).rank == ipopt.score_of(B).rank
    assert B in ipopt.score_of(A).tied_with


def test_same_seed_same_ranking(paper, selection) -> None:
    fast = {"pso": {"n_particles": 40, "iterations": 15, "position_tol_mm": 1e3}}
    again = select_scheme(paper, paper_trajectory("z0"), solvers=("pso",), seeds=(0, 1),
                          solver_options=fast, study_defaults=PAPER_DEFAULTS)
    first = [(s.scheme, s.rank) for s in selection.selections["pso"].scores]
    second = [(s.scheme, s.rank) for s in again.selections["pso"].scores]
    assert first == second
    np.testing.assert_array_equal(selection.selections["pso"].ik.q,
                                  again.selections["pso"].ik.q)


def test_workers_do_not_change_results(paper, selection) -> None:
    fast = {"pso": {"n_particles": 40, "iterations": 15, "position_tol_mm": 1e3}}
    parallel = select_scheme(paper, paper_trajectory("z0"), solvers=("pso", "ipopt", "qp"),
                             seeds=(0, 1), solver_options=fast, workers=2,
                             study_defaults=PAPER_DEFAULTS)
    for name in ("pso", "ipopt", "qp"):
        np.testing.assert_array_equal(parallel.selections[name].ik.q,
                                      selection.selections[name].ik.q)
        assert parallel.selections[name].scores == selection.selections[name].scores
    assert parallel.selections["pso"].options["n_particles"] == 40


def test_failures_cross_process_boundaries() -> None:
    import pickle

    from dualarm_opt.exceptions import IKFailedError, UnknownNameError

    error = pickle.loads(pickle.dumps(IKFailedError(7, 2, 12.5, 0.1, "Infeasible", "ipopt", 3,
                                                    "arm2")))
    assert (error.point_index, error.limb, error.position_error_mm) == (7, 2, 12.5)
    assert (error.solver, error.seed, error.limb_name) == ("ipopt", 3, "arm2")
    assert "(ipopt, seed 3) at point 7 (limb 2 'arm2')" in str(error)
    unknown = pickle.loads(pickle.dumps(UnknownNameError("solver", "x", ["a", "b"])))
    assert str(unknown) == "unknown solver 'x'; available: a, b"


def test_bad_arguments_fail_before_solving(paper) -> None:
    from dualarm_opt.exceptions import InvalidParameterError, UnknownNameError

    traj = paper_trajectory("z0")
    with pytest.raises(UnknownNameError, match="available: analytic, exact, ipopt, pso, qp"):
        select_scheme(paper, traj, solvers=("ipopt", "lbfgs"))
    with pytest.raises(UnknownNameError, match="difference method"):
        select_scheme(paper, traj, solvers=("ipopt",), difference="spline")
    with pytest.raises(InvalidParameterError):
        select_scheme(paper, traj, solvers=("ipopt",), tie_rtol=2.0)
    with pytest.raises(InvalidParameterError):
        select_scheme(paper, traj, solvers=("ipopt",), workers=0)


FAST_PSO = {"pso": {"n_particles": 30, "iterations": 10, "position_tol_mm": 5000.0}}


@pytest.fixture(scope="module")
def pso_seeds(paper):
    short = from_poses(paper_trajectory("z0").centres_mm[:12])
    return select_scheme(paper, short, solvers=("pso", "ipopt"), seeds=(3, 4, 5),
                         solver_options=FAST_PSO, workers=2, study_defaults=PAPER_DEFAULTS)


def test_seed_study_averages_q_over_seeds(pso_seeds) -> None:
    study = pso_seeds.seed_studies["pso"]
    assert [r.seed for r in study.runs] == [3, 4, 5]
    for scheme in pso_seeds.candidates:
        per_seed = [r.score_of(scheme).q_index for r in study.runs]
        assert study.mean_score_of(scheme).q_index == pytest.approx(np.mean(per_seed), rel=1e-12)
        assert study.q_std[scheme] == pytest.approx(np.std(per_seed, ddof=1), rel=1e-12)
    means = [s.q_index for s in study.mean_scores]
    assert means == sorted(means)
    assert study.mean_best == tuple(s.scheme for s in study.mean_scores if s.rank == 1)
    assert study.stable or ("over 3 seeds" in study.verdict and "seed 4:" in study.verdict)


def test_progress_per_point_with_workers(paper) -> None:
    short = from_poses(paper_trajectory("z1000").centres_mm[:6])
    calls: list[int] = []
    select_scheme(paper, short, solvers=("pso", "ipopt"), seeds=(0, 1), solver_options=FAST_PSO,
                  workers=2, progress=calls.append, study_defaults=PAPER_DEFAULTS)
    assert sorted(calls) == sorted(list(range(6)) * 3)


def test_failure_is_the_same_whatever_the_workers(paper) -> None:
    far = from_poses([[3000.0, 400.0, 0.0], [3300.0, 400.0, 0.0], [5000.0, 400.0, 0.0],
                      [7000.0, 400.0, 0.0]])
    messages = []
    for workers in (1, 2):
        with pytest.raises(IKFailedError) as info:
            select_scheme(paper, far, solvers=("pso", "ipopt"), seeds=(0, 1), workers=workers,
                          solver_options={"pso": {"n_particles": 20, "iterations": 5}},
                          study_defaults=PAPER_DEFAULTS)
        messages.append(str(info.value))
        assert (info.value.solver, info.value.seed) == ("pso", 0)
    assert messages[0] == messages[1]
    assert "(pso, seed 0) at point" in messages[0]


def test_best_of_is_the_seed_mean_best_for_a_stochastic_solver(selection) -> None:
    from dualarm_opt.exceptions import UnknownNameError

    assert selection.best_of("pso") == selection.seed_studies["pso"].mean_best
    assert selection.best_of("ipopt") == selection.selections["ipopt"].best
    with pytest.raises(UnknownNameError, match="solver 'lbfgs'"):
        selection.best_of("lbfgs")


def test_q_is_ranked_once_per_run(selection) -> None:
    for run in selection.selections.values():
        assert run.criteria.rankings["q_paper"] is run.scores
        assert all(s.q_index == s.value for s in run.scores)


def test_options_as_one_object_or_by_name(paper) -> None:
    from dataclasses import FrozenInstanceError

    from dualarm_opt.exceptions import InvalidParameterError, UnknownNameError
    from dualarm_opt.selection import SelectionOptions

    options = SelectionOptions(solvers=["ipopt"], seeds=[1], candidates=[A, B, C, D])
    assert options.solvers == ("ipopt",) and options.seeds == (1,)
    with pytest.raises(FrozenInstanceError):
        options.workers = 2  # type: ignore[misc]
    with pytest.raises(UnknownNameError, match="solver 'lbfgs'"):
        SelectionOptions(solvers=("lbfgs",))  # checked when made
    short = from_poses(paper_trajectory("z0").centres_mm[:5])
    by_object = select_scheme(paper, short, options)
    by_name = select_scheme(paper, short, solvers=("ipopt",), seeds=(1,),
                            candidates=[A, B, C, D])
    changed = select_scheme(paper, short, SelectionOptions(), solvers=("ipopt",), seeds=(1,),
                            candidates=[A, B, C, D])
    assert by_object.selections["ipopt"].scores == by_name.selections["ipopt"].scores
    assert changed.selections["ipopt"].scores == by_name.selections["ipopt"].scores
    with pytest.raises(InvalidParameterError, match="unknown selection option 'solver'"):
        select_scheme(paper, short, solver=("ipopt",))
    with pytest.raises(InvalidParameterError, match="options must be a SelectionOptions"):
        select_scheme(paper, short, ("ipopt",))  # type: ignore[arg-type]
