"""The application layer: each workflow's result, its study defaults applied, its progress shown.

Every workflow is checked against the library calls it composes (the same
numbers), the defaults it applies where the options leave a choice open, and
the stages it opens on the progress display its caller gives.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pytest

import dualarm_opt.app.paper_run as paper_run
from dualarm_opt.app.dynamics_run import DynamicsOptions, dynamics_schemes, run_dynamics
from dualarm_opt.app.home_run import run_home
from dualarm_opt.app.ik_run import IkOptions, run_ik
from dualarm_opt.app.progress import no_progress
from dualarm_opt.app.schemes_run import SchemesOptions, run_schemes
from dualarm_opt.app.select_run import SelectOptions, run_count, run_select
from dualarm_opt.app.solve_rate_run import SolveRateOptions, run_solve_rate
from dualarm_opt.app.statics_run import run_statics
from dualarm_opt.app.study import open_study
from dualarm_opt.exceptions import InvalidParameterError
from dualarm_opt.paper.published import PAPER_CANDIDATE_COUNT
from dualarm_opt.paper.trajectories import PAPER_POINTS
from dualarm_opt.physics.dynamics import ChainDynamics
from dualarm_opt.physics.statics import Payload, scheme_statics
from dualarm_opt.selection import select_scheme
from dualarm_opt.solvers import make_limb_solvers, solve_trajectory
from dualarm_opt.trajectory import from_poses, get_trajectory

DATA = Path(__file__).parents[1] / "dualarm_opt" / "data"


class Recorder:
    """A progress display that records each stage: [total, description, unit, steps]."""

    def __init__(self) -> None:
        self.stages: list[list[object]] = []

    @contextmanager
    def __call__(self, total: int | None, description: str,
                 unit: str = "pt") -> Iterator[Callable[[int], None]]:
        stage: list[object] = [total, description, unit, 0]
        self.stages.append(stage)

        def step(_index: int) -> None:
            stage[3] = int(stage[3]) + 1  # type: ignore[call-overload]

        yield step


@pytest.fixture(scope="module")
def paper_study():
    return open_study("paper")


@pytest.fixture(scope="module")
def panda_study():
    return open_study("dual-panda")


def test_no_progress_shows_nothing() -> None:
    with no_progress(3, "nothing") as step:
        assert step(0) is None


def test_a_study_applies_the_defaults_of_its_mechanism(paper_study, panda_study) -> None:
    assert paper_study.defaults.reference_configuration == "paper-initial"
    assert paper_study.published is not None and paper_study.published.source == "paper"
    assert len(paper_study.candidates()) == PAPER_CANDIDATE_COUNT == 26
    assert paper_study.trajectory(None).name == "z0"
    assert panda_study.trajectory(None).name == "panda-arc" and panda_study.published is None
    assert paper_study.limb_solvers("analytic").name == "analytic"
    with pytest.raises(InvalidParameterError, match="not offered for mechanism 'dual-panda'"):
        panda_study.limb_solvers("analytic")


def test_a_file_study_finds_its_home_with_one_step_per_limb(tmp_path) -> None:
    text = "\n".join(line for line in (DATA / "dual_panda.toml").read_text().splitlines()
                     if not line.startswith(("home = ", "urdf = ")))
    path = tmp_path / "m.toml"
    urdf = f'urdf = "{DATA / "panda_arm.urdf"}"'
    path.write_text(text.replace('base_link = "panda_link0"', f'{urdf}\nbase_link = "panda_link0"')
                    + "\n[platform]\nhome_xyz = [0.5, 0.0, 0.4]\n")
    shown = Recorder()
    study = open_study(str(path), shown)
    assert shown.stages == [[2, "home search", "limb", 2]]
    centres, _ = study.mechanism.platform_poses(study.mechanism.home_configuration[None])
    np.testing.assert_allclose(centres[0], [[500.0, 0.0, 400.0]] * 2, atol=1e-6)
    assert study.defaults.trajectory is None  # the file states none
    home = run_home(str(path), progress=shown)
    np.testing.assert_allclose(home.result.q, study.mechanism.home_configuration)
    assert shown.stages[-1] == [2, "home search", "limb", 2]


def test_schemes_take_the_study_defaults_and_the_published_counts(paper_study) -> None:
    run = run_schemes(paper_study, SchemesOptions())
    counts = (run.enumeration.valid_count, len(run.enumeration.balanced),
              len(run.enumeration.candidates))
    assert counts == (152, 58, 26) and run.enumeration.per_limb == (4, 4)
    assert run.published is paper_study.published
    lower = run_schemes(paper_study, SchemesOptions(min_score=40))
    assert len(lower.enumeration.candidates) > 26 and lower.published is paper_study.published
    named = run_schemes(paper_study, SchemesOptions(configuration="paper-initial"))
    assert named.published is paper_study.published
    assert run_schemes(paper_study, SchemesOptions(per_limb=4)).published is None


def test_ik_follows_the_study_trajectory_one_step_per_point(panda_study) -> None:
    shown = Recorder()
    result = run_ik(panda_study, IkOptions(solver="ipopt"), shown)
    direct = solve_trajectory(make_limb_solvers("ipopt", panda_study.mechanism),
                              get_trajectory("panda-arc"))
    np.testing.assert_array_equal(result.q, direct.q)
    assert shown.stages == [[direct.trajectory.n_points, "ipopt panda-arc", "pt",
                             direct.trajectory.n_points]]
    retimed = run_ik(panda_study, IkOptions(duration_s=10.0))
    assert retimed.trajectory.times_s[-1] == pytest.approx(10.0)


def test_dynamics_of_a_named_scheme_and_of_every_candidate(paper_study) -> None:
    joints = (1, 2, 3, 4, 9, 10, 11, 14)
    (scheme,) = dynamics_schemes(paper_study, joints)
    assert scheme.joints == joints
    assert dynamics_schemes(paper_study, None) == paper_study.candidates()
    payload = Payload(mass_kg=20.0)
    run = run_dynamics(paper_study, [scheme], DynamicsOptions(payload=payload))
    assert run.ik.trajectory.name == "z0" and run.ik.all_success
    expected = ChainDynamics(paper_study.mechanism).scheme_dynamics(
        [scheme], run.ik.q, run.ik.trajectory.times_s, payload)[0]
    np.testing.assert_array_equal(run.results[0].torques, expected.torques)


def test_solve_rate_passes_its_budget_to_the_solvers_that_take_one(panda_study) -> None:
    exact = run_solve_rate(panda_study, SolveRateOptions(limb="right", n=5, budget_ms=20.0))
    assert (exact.limb, exact.solver, exact.n) == ("right", "exact", 5)
    assert exact.solved == 5
    qp = run_solve_rate(panda_study, SolveRateOptions(solver="qp", n=3))  # qp takes no budget
    assert (qp.limb, qp.solver, qp.n) == ("left", "qp", 3)
    with pytest.raises(Exception, match="unknown limb 'middle'"):
        run_solve_rate(panda_study, SolveRateOptions(limb="middle"))


def test_select_ranks_the_study_candidates_as_select_scheme_does(paper_study, tmp_path) -> None:
    path = tmp_path / "short.csv"
    centres = get_trajectory("z0").centres_mm[:8]
    path.write_text("x,y,z\n" + "".join(f"{x},{y},{z}\n" for x, y, z in centres))
    shown = Recorder()
    result = run_select(paper_study, SelectOptions(trajectory=str(path), solvers=("ipopt",)),
                        shown)
    direct = select_scheme(paper_study.mechanism, from_poses(centres, name="short"),
                           solvers=("ipopt",), study_defaults=paper_study.defaults)
    assert len(result.candidates) == 26
    assert result.selections["ipopt"].scores == direct.selections["ipopt"].scores
    assert shown.stages == [[8, "select short", "pt", 8]]


def test_run_count_runs_a_deterministic_solver_once() -> None:
    assert run_count(("pso", "ipopt"), 3) == 4
    assert run_count(("exact",), 5) == 1


def test_statics_at_home_are_those_of_the_library(panda_study) -> None:
    payload = Payload(mass_kg=10.0)
    run = run_statics(panda_study, payload)
    mechanism = panda_study.mechanism
    assert run.where == "home" and run.schemes == panda_study.candidates()
    np.testing.assert_array_equal(run.q, mechanism.home_configuration)
    centre, rotation = mechanism.closure.closed_pose(run.q)
    np.testing.assert_array_equal(run.centre_mm, centre)
    expected = scheme_statics(mechanism, run.schemes[:3], run.q[None], centre[None],
                              rotation[None], payload)
    for got, want in zip(run.statics[:3], expected, strict=True):
        np.testing.assert_array_equal(got.torques, want.torques)


def test_statics_where_home_does_not_close_start_the_study_trajectory(paper_study) -> None:
    run = run_statics(paper_study, Payload(mass_kg=10.0))
    assert run.where == "start of trajectory z0 (solved by exact)"
    start = solve_trajectory(make_limb_solvers("exact", paper_study.mechanism),
                             get_trajectory("z0")).q[0]
    np.testing.assert_array_equal(run.q, start)
    assert len(run.schemes) == len(run.statics) == 26


def test_the_paper_workflow_runs_the_papers_solvers(monkeypatch, tmp_path) -> None:
    calls = []

    def fake_study(out, **options):
        calls.append((out, options))
        options["progress"](0)
        assert options["add"]() == "the pipeline's files"
        return "the study"

    monkeypatch.setattr(paper_run, "run_paper_study", fake_study)
    monkeypatch.setattr(paper_run, "run_mechanism_study",
                        lambda spec, progress: ("studied", spec))
    monkeypatch.setattr(paper_run, "pipeline_outputs", lambda study: "the pipeline's files")
    shown = Recorder()
    run = paper_run.run_paper(tmp_path, seeds=(4, 5), workers=2, progress=shown)
    assert run == paper_run.PaperRun("the study", ("studied", paper_run.paper_spec()))
    ((out, options),) = calls
    assert out == tmp_path and options["solvers"] == paper_run.PAPER_SOLVERS == ("pso", "ipopt")
    assert (options["seeds"], options["workers"]) == ((4, 5), 2)
    assert options["added_names"] == paper_run.PIPELINE_FILES
    assert shown.stages == [[2 * 3 * PAPER_POINTS, "paper study", "pt", 1]]


def test_the_papers_spec_is_the_paper_studys_settings() -> None:
    """The packaged study_paper.toml says what the paper study uses (they cannot drift)."""
    from dualarm_opt.paper.physics import PAPER_MOTORS, PAPER_PAYLOAD
    from dualarm_opt.paper.published import PAPER_CANDIDATE_COUNT, PAPER_TABLE1
    from dualarm_opt.paper.robot import PAPER_DEFAULTS
    from dualarm_opt.paper.trajectories import PAPER_TRAJECTORIES

    spec = paper_run.paper_spec()
    assert (spec.mechanism, spec.trajectory) == ("paper", PAPER_TRAJECTORIES[0])
    assert (spec.payload_kg, spec.motor_mass_kg, spec.rotor_inertia_kg_m2) == (
        PAPER_PAYLOAD.mass_kg, PAPER_MOTORS.mass_kg, PAPER_MOTORS.rotor_inertia_kg_m2)
    assert not np.any(PAPER_PAYLOAD.com_mm)  # at the platform centre: the output frame
    assert (spec.per_limb, spec.candidates, spec.configuration) == (
        PAPER_DEFAULTS.per_limb, PAPER_CANDIDATE_COUNT, PAPER_DEFAULTS.reference_configuration)
    assert spec.designers == tuple(str(j) for j in PAPER_TABLE1["z0"].joints)


def test_design_of_a_spec_scheme_builds_its_optimum(tmp_path) -> None:
    from dualarm_opt.app.design_run import run_design
    from dualarm_opt.design import design
    from dualarm_opt.design.spec import load_design_spec
    from dualarm_opt.trajectory import arc

    short = arc(n_points=11, name="short")
    (tmp_path / "short.csv").write_text(
        "x,y,z\n" + "".join(f"{x},{y},{z}\n" for x, y, z in short.centres_mm))
    scheme = (1, 2, 3, 4, 9, 11, 13, 14)
    (tmp_path / "d.toml").write_text(
        f'mechanism = "paper"\ntrajectories = ["short.csv"]\nscheme = {list(scheme)}\n'
        'objective = "q_paper"\nstarts = 1\n[parameters.l3_mm]\nlower = 150.0\n'
        "upper = 500.0\n")
    spec = load_design_spec(tmp_path / "d.toml")
    shown = Recorder()
    run = run_design(spec, workers=1, progress=shown)
    direct = design("paper", spec.trajectories, scheme, "q_paper", spec.parameters, starts=1)
    assert run.result.parameters == direct.parameters
    assert run.result.objective == pytest.approx(direct.objective, rel=1e-9)
    l3 = run.result.parameters["l3_mm"]
    np.testing.assert_allclose([limb.base[1, 3] for limb in run.mechanism.limbs], [l3, -l3])
    assert (run.ranked, run.grid, run.grid_defaults) == ((), None, {})
    assert shown.stages[0][:3] == [1, "design starts", "start"]
