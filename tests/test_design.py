"""Design by optimisation: the NLP's result closes the chain, beats the grid, and errors are clear.

The paper robot with its lengths l2 and l3 free. The closure is checked by
the independent closed-form model of the tests (``reference_model``) built
with the optimal lengths; the grid is the same NLP with the lengths fixed.
Short trajectories (11 points) keep the solves quick.
"""

from __future__ import annotations

import itertools
import json

import casadi as ca
import numpy as np
import pytest
from reference_model import DualArmRobot
from test_bad_input import cli

from dualarm_opt.design import (
    DesignInfeasibleError,
    DesignParameterError,
    DesignProblem,
    design,
    design_setup,
)
from dualarm_opt.design.design import reevaluate
from dualarm_opt.design.grid import design_grid
from dualarm_opt.design.tasks import solve_point, solve_points, tracked_paths
from dualarm_opt.exceptions import UnknownNameError
from dualarm_opt.paper.robot import RobotParameters
from dualarm_opt.physics.statics import Payload
from dualarm_opt.schemes import enumerate_schemes
from dualarm_opt.trajectory import arc

SCHEME = (1, 2, 3, 4, 9, 11, 13, 14)
BOUNDS = {"l2_mm": (100.0, 400.0), "l3_mm": (150.0, 500.0)}
SHORT = arc(n_points=11, name="short")


@pytest.fixture(scope="module")
def optimum():
    """A two-start design on the short arc, with a margin bound."""
    return design("paper", [SHORT], SCHEME, "q_paper", BOUNDS, starts=2, seed=1,
                  min_margin=0.005, limit_margin=0.01)


@pytest.fixture(scope="module")
def problem():
    return DesignProblem(design_setup("paper", [SHORT], SCHEME, "q_paper", BOUNDS))


def test_optimum_closes_the_chain_in_the_reference_model(optimum) -> None:
    lengths = optimum.parameters
    model = DualArmRobot(RobotParameters(l2_mm=lengths["l2_mm"], l3_mm=lengths["l3_mm"]))
    from dualarm_opt.mechanism.parameters import build_mechanism

    planned, _ = build_mechanism("paper", lengths).tool_targets(SHORT.centres_mm,
                                                                SHORT.rotations)
    reached, _ = model.tool_poses_many(optimum.paths[0])
    assert np.abs(reached - planned).max() < 1e-8  # mm
    assert optimum.check.feasible
    assert optimum.check.min_margin >= 0.005 - 1e-9
    q = optimum.paths[0]
    limits = build_mechanism("paper", lengths)
    assert np.all(q >= limits.lower_limits + 0.01 - 1e-9)
    assert np.all(q <= limits.upper_limits - 0.01 + 1e-9)
    assert all(lo <= lengths[n] <= hi for n, (lo, hi) in BOUNDS.items())


def test_result_reports_every_start_and_both_numbers(optimum) -> None:
    assert len(optimum.starts) == 2
    assert optimum.starts[0].start == {"l2_mm": 200.0, "l3_mm": 250.0}  # own design
    best = min(s.objective for s in optimum.starts if s.feasible)
    assert optimum.objective == best
    # The NLP optimises the redundancy too: at most the tracker's paths at the optimum,
    # and at most the same NLP at the mechanism's own design.
    assert optimum.objective <= optimum.reevaluated
    assert optimum.objective <= optimum.objective_default


def test_every_start_ends_no_worse_than_its_fixed_design(optimum) -> None:
    """A start frees the parameters from its point's fixed-design solution, never worse."""
    problem = DesignProblem(design_setup("paper", [SHORT], SCHEME, "q_paper", BOUNDS,
                                         min_margin=0.005, limit_margin=0.01))
    for start in optimum.starts:
        fixed = solve_point(problem, np.array(list(start.start.values())), fixed=True)
        assert fixed.feasible and start.feasible
        assert start.objective <= fixed.objective * (1 + 1e-9)
        assert start.status.startswith("fixed: ")


def test_optimum_beats_every_point_of_a_coarse_grid(problem) -> None:
    result = design("paper", [SHORT], SCHEME, "q_paper", BOUNDS, starts=3, seed=0)
    grid = design_grid(problem, 3)
    assert np.isfinite(grid.objective).sum() >= 5
    assert result.objective <= np.nanmin(grid.objective) * (1 + 1e-6)


def test_one_parameter_optimum_is_the_best_fixed_design_to_6_mm() -> None:
    """Fixed designs of l1 under rms_torque: none beats the NLP's optimum, which is found to 6 mm.

    The loads fall as the parallelogram links shorten, until the arc leaves
    the arms' reach (near l1 = 1000 mm): the optimum is on the closure
    constraint, not on a bound. (``rms_torque`` because its fixed-design
    NLPs converge; Q's are flat in the limbs' self-motion, so its grid values
    are only local improvements.) A coarse grid (7 points, 100 mm apart)
    shows that shape and that none of its points is better; the fixed designs
    one step of a 101-point grid (6 mm) either side of the optimum show that
    it is the best to that resolution: the shorter is out of reach or worse,
    the longer feasible and worse. (The 101-point grid itself solved 101
    fixed designs for the same bracket, 224 s.)
    """
    bounds = {"l1_mm": (900.0, 1500.0)}
    payload = Payload(mass_kg=50.0)
    setup = design_setup("paper", [SHORT], SCHEME, "rms_torque", bounds, payload=payload)
    problem = DesignProblem(setup)
    grid = design_grid(problem, 7)
    result = design("paper", [SHORT], SCHEME, "rms_torque", bounds, starts=2, seed=0,
                    payload=payload)
    assert np.isnan(grid.objective[0]) and np.isfinite(grid.objective[-1])  # 900 mm: too short
    best, axis = grid.best, grid.axes[0]
    assert 0 < best < axis.size - 1
    assert np.all(np.diff(grid.objective[best:]) > 0)  # longer links, larger loads
    assert result.objective <= grid.objective[best] * (1 + 1e-6)
    optimum = result.parameters["l1_mm"]
    assert axis[best - 1] <= optimum <= axis[best + 1]
    step = (bounds["l1_mm"][1] - bounds["l1_mm"][0]) / 100
    shorter, longer = solve_points(problem, [np.array([optimum - step]),
                                             np.array([optimum + step])], fixed=True)
    assert not np.isfinite(shorter.objective) or shorter.objective >= result.objective * (1 - 1e-9)
    assert np.isfinite(longer.objective) and longer.objective >= result.objective * (1 - 1e-9)


def test_gradients_against_finite_differences(problem) -> None:
    """The criterion's gradient in q, and the closure's Jacobian in p, by central differences."""
    p = np.array([220.0, 330.0])
    q = tracked_paths(problem, p)[0]
    rng = np.random.default_rng(3)
    q = q + 1e-3 * rng.standard_normal(q.shape)
    x = np.concatenate([p, q.ravel()])
    value = problem._value
    gradient = np.asarray(ca.Function("g", [s := ca.SX.sym("x", x.size)],
                                      [ca.gradient(value(s), s)])(x)).ravel()
    for k in [0, 1, 2, 40, 77, x.size - 1]:
        h = 1e-5
        up, down = x.copy(), x.copy()
        up[k] += h
        down[k] -= h
        fd = (float(value(up)) - float(value(down))) / (2 * h)
        assert fd == pytest.approx(gradient[k], rel=1e-5, abs=1e-9 * np.abs(gradient).max())
    closure = problem._closure[0]
    c, r = SHORT.centres_mm[3], SHORT.rotations[3].ravel()
    qi = q[3, :7]
    jac = np.asarray(ca.Function("j", [ps := ca.SX.sym("p", 2)],
                                 [ca.jacobian(closure(qi, ps, c, r), ps)])(p))
    for i in range(2):
        h = 1e-4
        step = np.eye(2)[i] * h
        fd = (np.asarray(closure(qi, p + step, c, r)) - np.asarray(closure(qi, p - step, c, r)))
        np.testing.assert_allclose(fd.ravel() / (2 * h), jac[:, i], rtol=1e-6, atol=1e-12)


def test_unreachable_design_is_infeasible(capsys, tmp_path) -> None:
    short_arms = {"l2_mm": (100.0, 110.0), "l3_mm": (2000.0, 2010.0)}
    with pytest.raises(DesignInfeasibleError, match="infeasible") as info:
        design("paper", [SHORT], SCHEME, "q_paper", short_arms, starts=2)
    assert all(s.status.startswith("unreachable") for s in info.value.starts)
    spec = tmp_path / "far.toml"  # on the short arc too (z0's 91 points: twice the time)
    spec.write_text(_spec(l3=(2000.0, 2010.0), starts=2).replace('["z0"]', '["short.csv"]'))
    _write_short_csv(tmp_path)
    code, _out, err = cli(capsys, ["design", str(spec), "--out", str(tmp_path / "o"),
                                   "--workers", "1"])
    assert code == 1 and len(err.strip().splitlines()) == 1 and "infeasible" in err
    assert not (tmp_path / "o").exists()


def _invalid_scheme() -> tuple[int, ...]:
    from dualarm_opt.mechanism.parameters import build_mechanism

    mechanism = build_mechanism("paper", {"l2_mm": 200.0, "l3_mm": 250.0})
    valid = {s.joints for s in enumerate_schemes(mechanism, mechanism.home_configuration).valid}
    return next(c for c in itertools.combinations(range(1, 15), 8) if c not in valid)


def test_api_errors() -> None:
    with pytest.raises(DesignParameterError, match="no parameter 'l9_mm'"):
        design("paper", [SHORT], SCHEME, "q_paper", {"l9_mm": (1.0, 2.0)})
    with pytest.raises(DesignParameterError, match="below the upper"):
        design("paper", [SHORT], SCHEME, "q_paper", {"l2_mm": (300.0, 300.0)})
    with pytest.raises(UnknownNameError):
        design("paper", [SHORT], SCHEME, "fastest", BOUNDS)
    with pytest.raises(DesignParameterError, match="starts"):
        design("paper", [SHORT], SCHEME, "q_paper", BOUNDS, starts=0)
    with pytest.raises(DesignParameterError, match="not valid at the start design"):
        design("paper", [SHORT], _invalid_scheme(), "q_paper", BOUNDS, starts=1)


def _spec(l2=(100.0, 400.0), l3=(150.0, 500.0), starts=1, objective="q_paper",
          extra="") -> str:
    return (f'mechanism = "paper"\ntrajectories = ["z0"]\nscheme = {list(SCHEME)}\n'
            f'objective = "{objective}"\nstarts = {starts}\n{extra}'
            f"[parameters.l2_mm]\nlower = {l2[0]}\nupper = {l2[1]}\n"
            f"[parameters.l3_mm]\nlower = {l3[0]}\nupper = {l3[1]}\n")


@pytest.mark.parametrize(("text", "message"), [
    (_spec().replace("l3_mm]", "l9_mm]"), "no parameter 'l9_mm'"),
    (_spec(l2=(300.0, 200.0)), "must be below upper"),
    (_spec(objective="fastest"), "objective 'fastest' is unknown"),
    (_spec(starts=0), "starts must be an integer >= 1"),
    (_spec(extra="colour = 1\n"), "unknown key 'colour'"),
    (_spec().replace("scheme = [1, 2", "scheme = [1, 1"), "distinct joint numbers"),
])
def test_bad_spec_is_one_line_exit_2(capsys, tmp_path, text, message) -> None:
    spec = tmp_path / "bad.toml"
    spec.write_text(text)
    code, _out, err = cli(capsys, ["design", str(spec), "--out", str(tmp_path / "o"),
                                   "--workers", "1"])
    assert code == 2, err
    assert len(err.strip().splitlines()) == 1 and message in err
    assert not (tmp_path / "o").exists()


def _write_short_csv(folder) -> None:
    """The short arc as a trajectory file ``short.csv`` in ``folder``, for the CLI's specs."""
    rows = "\n".join(f"{x},{y},{z}" for x, y, z in SHORT.centres_mm)
    (folder / "short.csv").write_text("x,y,z\n" + rows + "\n")


def test_cli_writes_a_complete_folder(capsys, tmp_path) -> None:
    spec = tmp_path / "d.toml"
    spec.write_text(_spec(starts=1).replace('["z0"]', '["short.csv"]'))
    _write_short_csv(tmp_path)
    code, _out, err = cli(capsys, ["design", str(spec), "--out", str(tmp_path / "o"),
                                   "--workers", "1", "--grid", "2"])
    assert code == 0, err
    data = json.loads((tmp_path / "o" / "design.json").read_text())
    for key in ("parameters", "objective", "objective_default", "reevaluated", "status",
                "time_s", "starts"):
        assert key in data
    assert data["objective"] <= data["grid"]["best_objective"] * (1 + 1e-6)
    lines = (tmp_path / "o" / "paths.csv").read_text().splitlines()
    assert len(lines) == 1 + SHORT.n_points and lines[0].count(",") == 2 + 14 - 1
    assert len((tmp_path / "o" / "grid.csv").read_text().splitlines()) == 1 + 4
    assert (tmp_path / "o" / "grid.png").stat().st_size > 1000


@pytest.mark.parametrize("objective", ["q_paper", "rms_torque", "peak_torque"])
def test_objective_is_the_library_criterion(objective) -> None:
    """At the tracker's paths the NLP's criterion is the selection's; a fixed solve improves it."""
    payload = None if objective == "q_paper" else Payload(mass_kg=50.0)
    problem = DesignProblem(design_setup("paper", [SHORT], SCHEME, objective, BOUNDS,
                                         payload=payload))
    p = np.array([220.0, 330.0])
    paths = tracked_paths(problem, p)
    start = problem.objective_value(p, paths)
    assert start == pytest.approx(reevaluate(problem, p), rel=1e-9)
    solution = problem.solve(p, paths, fixed=True)
    assert problem.check(solution).feasible
    assert solution.objective <= start * (1 + 1e-9)
    np.testing.assert_array_equal(solution.parameters, p)


def test_candidates_are_optimised_and_ranked(capsys, tmp_path, monkeypatch) -> None:
    """``scheme = "candidates"``: each candidate gets its design; design.json ranks them."""
    import dualarm_opt.selection as selection

    every = selection.default_candidates
    monkeypatch.setattr(selection, "default_candidates", lambda m, d: every(m, d)[:2])
    spec = tmp_path / "c.toml"
    text = _spec(starts=1).replace('["z0"]', '["short.csv"]')
    spec.write_text(text.replace(f"scheme = {list(SCHEME)}", 'scheme = "candidates"'))
    rows = "\n".join(f"{x},{y},{z}" for x, y, z in SHORT.centres_mm)
    (tmp_path / "short.csv").write_text("x,y,z\n" + rows + "\n")
    code, _out, err = cli(capsys, ["design", str(spec), "--out", str(tmp_path / "o"),
                                    "--workers", "1"])
    assert code == 0, err
    data = json.loads((tmp_path / "o" / "design.json").read_text())
    ranked = [c["objective"] for c in data["candidates"]]
    assert len(ranked) == 2 and ranked == sorted(ranked)
    assert data["objective"] == ranked[0]


def test_bad_api_arguments_name_the_problem() -> None:
    """Checked before any solve: a load objective without a payload, a bad seed, bad bounds,
    two trajectories of one name, a limit margin wider than a joint's range."""
    with pytest.raises(DesignParameterError, match="needs a payload"):
        design("paper", [SHORT], SCHEME, "rms_torque", BOUNDS)
    with pytest.raises(DesignParameterError, match="seed must be an integer"):
        design("paper", [SHORT], SCHEME, "q_paper", BOUNDS, seed=-1)
    with pytest.raises(DesignParameterError, match="bounds must be two numbers"):
        design("paper", [SHORT], SCHEME, "q_paper", {"l2_mm": 100.0})
    with pytest.raises(DesignParameterError, match="two trajectories are named 'short'"):
        design("paper", [SHORT, SHORT], SCHEME, "q_paper", BOUNDS)
    with pytest.raises(DesignParameterError, match="leaves no room for joint"):
        design("paper", [SHORT], SCHEME, "q_paper", BOUNDS, limit_margin=10.0)
