"""Dynamics against hostile input (issue 34): singular crossings, singular schemes, bounds, types.

Each crossing and singular point the library reports is checked by means it
does not use: numpy's determinant and SVD of the passive block of the loop
closure, the statics' own singularity test, and refined paths on which the
margin must keep falling and the forces keep growing.
"""

from __future__ import annotations

import json
import re
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

import dualarm_opt.physics.dynamics as dynamics_module
from dualarm_opt import (
    Payload,
    get_mechanism,
    get_study_defaults,
    make_limb_solvers,
    select_scheme,
    solve_trajectory,
)
from dualarm_opt.arguments import NEGATIVE_NUMBERS, build_parser
from dualarm_opt.cli import main
from dualarm_opt.exceptions import InvalidInputError, InvalidParameterError, MechanismFileError
from dualarm_opt.mechanism.closure import loop_closure
from dualarm_opt.mechanism.inertia import MAX_INERTIA_KG_M2, MAX_MASS_KG, LinkInertia
from dualarm_opt.paper.robot import PAPER_DEFAULTS
from dualarm_opt.physics.dynamics import ChainDynamics, Motors, SchemeDynamics, check_regular
from dualarm_opt.physics.singularity import NEAR_SINGULARITY_MARGIN, PathSingularity
from dualarm_opt.physics.statics import MAX_PAYLOAD_KG, scheme_statics
from dualarm_opt.report.dynamics import dynamics_json, dynamics_text, singularity_warning
from dualarm_opt.schemes import DEFAULT_RTOL, scheme_for, scheme_joint_sets
from dualarm_opt.selection import default_candidates, evaluate_criteria
from dualarm_opt.trajectory import arc, panda_arc

DATA = Path(__file__).parent / "data"
PANDA_AND_SIX = DATA / "panda_and_six.toml"
DYNAMIC_CRITERIA = ("dyn_peak_torque", "dyn_rms_torque", "dyn_peak_power", "energy_J")


def _no_constants(text: str) -> object:
    """``json.loads`` that fails on NaN and Infinity, which are not JSON."""
    def refuse(constant: str) -> None:
        raise AssertionError(f"{constant} in the JSON")

    return json.loads(text, parse_constant=refuse)


def _passive_blocks(mechanism, q: np.ndarray, passive: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Numpy's det and relative smallest singular value of a passive block of K, per point.

    Raw (unscaled) twists about the world origin: nothing the library's
    singularity report computes with.
    """
    twists = mechanism.twists_many(q)
    k = loop_closure([twists[:, :, cols] for cols in mechanism.limb_slices])
    blocks = k[:, :, passive]
    smallest = np.linalg.svd(blocks, compute_uv=False)[:, -1]
    return np.linalg.det(blocks), smallest / np.linalg.norm(k, 2, axis=(1, 2))


@pytest.fixture(scope="module")
def panda_path():
    """The dual Panda on its arc: mechanism, trajectory, solvers, joint path, every candidate."""
    mechanism = get_mechanism("dual-panda")
    trajectory = panda_arc()
    solvers = make_limb_solvers("ipopt", mechanism)
    q = solve_trajectory(solvers, trajectory).q
    candidates = default_candidates(mechanism, get_study_defaults("dual-panda"))
    results = ChainDynamics(mechanism).scheme_dynamics(candidates, q, trajectory.times_s,
                                                       Payload(mass_kg=5.0))
    return mechanism, trajectory, solvers, q, candidates, results


def test_every_crossing_is_a_sign_change_of_det_k_p(panda_path) -> None:
    """The crossings of every candidate are where numpy's det of the raw K_P changes sign.

    The margins are the statics' (its own SVDs of the scaled blocks), point by point.
    """
    mechanism, _, _, q, candidates, results = panda_path
    _, passive = scheme_joint_sets(mechanism, candidates)
    centres, rotations = mechanism.platform_poses(q)
    statics = scheme_statics(mechanism, candidates, q, centres[:, 0], rotations[:, 0],
                             Payload(mass_kg=5.0))
    crossing = 0
    for j, (result, still) in enumerate(zip(results, statics, strict=True)):
        found = result.singularity
        assert found is not None and not found.singular_points
        det, _ = _passive_blocks(mechanism, q, passive[j])
        assert found.crossings == tuple(np.flatnonzero(np.sign(det[:-1]) != np.sign(det[1:])))
        assert found.bounded == (not found.crossings)
        crossing += bool(found.crossings)
        margin = still.singularity_margin
        assert found.min_margin == pytest.approx(margin.min(), rel=1e-6)
        assert margin[found.min_margin_point] == pytest.approx(margin.min(), rel=1e-6)
        assert found.low_margin_points == tuple(np.flatnonzero(margin < NEAR_SINGULARITY_MARGIN))
    assert 0 < crossing < len(results)  # the check has both kinds to tell apart


def test_a_crossing_is_a_singularity_on_the_path_between_the_points(panda_path) -> None:
    """Refined twice tenfold around a crossing, the margin falls and the forces grow.

    The scheme is the crossing one whose two samples are farthest from
    singular (the hardest to see): on the path solved between them (IK
    warm-started from the first), numpy's smallest singular value of K_P
    falls more than a hundredfold and the peak force grows more than
    fivefold, as near a singular configuration; a dip that does not reach
    zero would level off.
    """
    mechanism, trajectory, solvers, q, candidates, results = panda_path
    _, passive = scheme_joint_sets(mechanism, candidates)
    found = [(float(_passive_blocks(mechanism, q[i:i + 2], passive[j])[1].min()), j, i)
             for j, r in enumerate(results) for i in r.singularity.crossings]
    sampled_margin, j, i = max(found)
    scheme, chain = candidates[j], ChainDynamics(mechanism)
    sampled_peak = np.abs(results[j].torques[i:i + 2]).max()
    step = (np.pi / 2) / (trajectory.n_points - 1)  # panda-arc: a quarter circle
    start, q_start = i * step, q[i]
    for _ in range(2):
        sub = arc(centre_mm=(400.0, 0.0), angle_rad=step, z_mm=400.0, n_points=11, name="sub",
                  start_mm=(400.0 + 100.0 * np.cos(start), 100.0 * np.sin(start)))
        q_sub = solve_trajectory(solvers, sub, q_start=q_start).q
        refined = chain.scheme_dynamics([scheme], q_sub, sub.times_s, Payload(mass_kg=5.0))[0]
        det, margin = _passive_blocks(mechanism, q_sub, passive[j])
        signs = np.flatnonzero(np.sign(det[:-1]) != np.sign(det[1:]))
        assert refined.singularity.crossings == tuple(signs) and len(signs) == 1
        start, step, q_start = start + signs[0] * step / 10, step / 10, q_sub[signs[0]]
    assert margin.min() < sampled_margin / 100
    assert np.abs(refined.torques).max() > 5 * sampled_peak


def test_the_dynamics_command_marks_a_crossing_scheme(capsys, panda_path) -> None:
    results = panda_path[-1]
    result = next(r for r in results if r.singularity.crossings)
    joints = " ".join(map(str, result.scheme.joints))
    code = main(["dynamics", "--mechanism", "dual-panda", "--scheme", joints, "--payload-kg", "5",
                 "--json"])
    out, err = capsys.readouterr()
    (scheme,) = _no_constants(out)["schemes"]
    found = scheme["singularity"]
    assert code == 0 and found["forces_bounded"] is False
    assert found["crossings"] == [[i, i + 1] for i in result.singularity.crossings]
    assert scheme["peak_torque"] == pytest.approx(result.peak_torque, rel=1e-9)
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("dualarm-opt: warning: actuation singular")
    first = result.singularity.crossings[0]
    assert f"{joints} between points {first} and {first + 1}" in lines[0]


def test_the_dynamic_criteria_rank_a_crossing_scheme_last(panda_path) -> None:
    """``select``: a crossing scheme with the smallest sampled forces still ranks last."""
    mechanism, trajectory, _, _, _, results = panda_path
    crossing = min((r for r in results if not r.bounded), key=lambda r: r.peak_torque)
    regular = sorted((r for r in results if r.bounded), key=lambda r: -r.peak_torque)[:2]
    assert all(r.peak_torque > crossing.peak_torque for r in regular)  # sampled: it would win
    chosen = [crossing.scheme, *(r.scheme for r in regular)]
    selection = select_scheme(mechanism, trajectory, solvers=("ipopt",), candidates=chosen,
                              criteria=DYNAMIC_CRITERIA, payload=Payload(mass_kg=5.0))
    run = selection.selections["ipopt"].criteria
    for name in DYNAMIC_CRITERIA:
        assert run.rank_of(crossing.scheme, name) == 3
        assert run.value(crossing.scheme, name) == np.inf
    assert run.value(regular[0].scheme, "dyn_peak_torque") == regular[0].peak_torque
    assert run.recommended != crossing.scheme


def _hand_built(scheme, torques, *, crossings=(), singular=()) -> SchemeDynamics:
    n = torques.shape[0]
    return SchemeDynamics(scheme, np.linspace(0.0, 1.0, n), torques, np.ones_like(torques),
                          PathSingularity(1e-5 if crossings or singular else 0.1, 0,
                                          tuple(singular), tuple(singular), tuple(crossings)))


def test_unbounded_schemes_rank_last_by_every_rule() -> None:
    """Lexicographic and weighted, a crossing or singular scheme is never recommended.

    Nor does its infinite criterion flatten the others' scale: between the
    two bounded schemes the smaller forces still win under the weights.
    """
    paper = get_mechanism("paper")
    a, b, c, d = default_candidates(paper, PAPER_DEFAULTS)[:4]
    small = np.full((5, 8), 1.0)
    singular_forces = np.full((5, 8), 1.0)
    singular_forces[2] = np.inf
    schemes = [_hand_built(a, small, crossings=(2,)), _hand_built(b, small * 50.0),
               _hand_built(c, singular_forces, singular=(2,)), _hand_built(d, small * 20.0)]
    for weights in (None, {"dyn_peak_torque": 1.0, "energy_J": 1.0}, {"dyn_peak_torque": 1.0}):
        result = evaluate_criteria([a, b, c, d], DYNAMIC_CRITERIA, [1.0] * 4,
                                   dynamics=schemes, weights=weights)
        assert result.recommended == d
        assert all(result.rank_of(s, n) > result.rank_of(r, n) for s in (a, c) for r in (b, d)
                   for n in DYNAMIC_CRITERIA)
        if weights is not None:
            scores = result.recommendation.scores
            assert scores is not None and scores[3] < scores[1] <= scores[0] == scores[2]
    # Best on Q with unbounded forces: the weights never recommend it over a bounded one.
    result = evaluate_criteria([a, b], ("q_paper", "dyn_peak_torque"), [0.1, 5.0],
                               dynamics=schemes[:2], weights={"q_paper": 10.0,
                                                              "dyn_peak_torque": 1.0})
    assert result.recommended == b
    assert result.recommendation.scores is not None
    assert result.recommendation.scores[0] < result.recommendation.scores[1]


def test_a_singular_point_gives_infinite_figures_and_never_nan() -> None:
    paper = get_mechanism("paper")
    torques = np.full((5, 8), 2.0)
    torques[3] = np.inf
    result = SchemeDynamics(default_candidates(paper, PAPER_DEFAULTS)[0], np.linspace(0.0, 1.0, 5),
                            torques, np.zeros((5, 8)), PathSingularity(0.0, 3, (3,), (3,)))
    figures = [result.peak_torque, result.rms_torque, result.peak_power, result.energy_j]
    assert figures == [np.inf] * 4 and not np.isnan(result.power).any()
    text = dynamics_text(paper, "t", "ipopt", [result])
    assert "singular" in text and not re.search(r"\b(inf|nan)\b", text)
    report = json.dumps(dynamics_json(paper, "t", "ipopt", [result]))
    assert _no_constants(report)["schemes"][0]["peak_torque"] is None
    with pytest.raises(InvalidInputError, match="singular at 1 of the 5 path points"):
        check_regular(result)


def test_the_per_actuator_columns_are_labelled_with_units() -> None:
    paper = get_mechanism("paper")
    schemes = default_candidates(paper, PAPER_DEFAULTS)[:2]
    results = [_hand_built(s, np.arange(40.0).reshape(5, 8) + k) for k, s in enumerate(schemes)]
    text = dynamics_text(paper, "t", "ipopt", results)
    block = text[text.index("Per actuator"):].splitlines()
    assert "peak / RMS force" in block[0] and "[N m; N for a prismatic actuator]" in block[0]
    assert block[1].split()[0] == "#" and block[1].count("actuator") == 8
    for k, scheme in enumerate(schemes):
        cells = re.findall(r"J(\d+) ", block[3 + k])
        assert [int(j) for j in cells] == list(scheme.joints)


@pytest.fixture(scope="module")
def paper_short():
    """The paper robot on a short arc: mechanism, joint path, times."""
    paper = get_mechanism("paper")
    trajectory = arc(z_mm=0.0, n_points=9, speed_mm_s=200.0, name="short")
    q = solve_trajectory(make_limb_solvers("ipopt", paper), trajectory).q
    return paper, q, trajectory.times_s


def test_a_singular_scheme_is_singular_for_the_statics_too(paper_short) -> None:
    """1-8 is singular at every point: the dynamics' singular points are the statics'."""
    paper, q, times = paper_short
    scheme = scheme_for(paper, range(1, 9))
    (result,) = ChainDynamics(paper).scheme_dynamics([scheme], q, times)
    centres, rotations = paper.platform_poses(q)
    (statics,) = scheme_statics(paper, [scheme], q, centres[:, 0], rotations[:, 0],
                                Payload(mass_kg=1.0))
    assert result.singularity.singular_points == tuple(
        np.flatnonzero(statics.singularity_margin <= DEFAULT_RTOL))
    assert len(result.singularity.singular_points) == len(times)
    assert np.isinf(result.torques).all() and not np.isnan(result.power).any()


def test_the_command_refuses_a_singular_scheme(capsys, tmp_path) -> None:
    out, plot = tmp_path / "tau.csv", tmp_path / "tau.png"
    code = main(["dynamics", "--scheme", "1 2 3 4 5 6 7 8", "--trajectory", "z0",
                 "--out", str(out), "--plot", str(plot)])
    stdout, err = capsys.readouterr()
    assert code == 2 and stdout == "" and len(err.strip().splitlines()) == 1
    assert err.startswith("dualarm-opt: error: scheme 1 2 3 4 5 6 7 8 (S11 ")
    assert "is singular at every point" in err and not list(tmp_path.iterdir())


def test_a_candidate_singular_at_a_point_is_null_and_flagged(capsys) -> None:
    """The Panda + six-joint file on the Panda's arc: three candidates meet a singular pose.

    Their figures are null in the JSON (never NaN or Infinity) and 'singular'
    in the text; their singular points are those where the statics finds
    them singular; one warning line names them.
    """
    args = ["dynamics", "--mechanism", str(PANDA_AND_SIX), "--trajectory", "panda-arc",
            "--payload-kg", "3"]
    assert main([*args, "--json"]) == 0
    out, err = capsys.readouterr()
    report = _no_constants(out)
    singular = [s for s in report["schemes"] if s["singularity"]["singular_points"]]
    warned = [line for line in err.splitlines() if "actuation singularities" in line]
    assert singular and len(warned) == 1 and "singular at a path point" in warned[0]
    assert all(line.startswith("dualarm-opt: warning: ") for line in err.splitlines())
    assert all(s["peak_torque"] is None and s["energy_J"] is None for s in singular)
    assert all(s["peak_torque"] is not None for s in report["schemes"] if s not in singular)
    mechanism = get_mechanism(str(PANDA_AND_SIX))
    q = solve_trajectory(make_limb_solvers("ipopt", mechanism), panda_arc()).q
    centres, rotations = mechanism.platform_poses(q)
    schemes = [scheme_for(mechanism, s["joints"]) for s in singular]
    statics = scheme_statics(mechanism, schemes, q, centres[:, 0], rotations[:, 0],
                             Payload(mass_kg=3.0))
    for entry, loads in zip(singular, statics, strict=True):
        assert entry["singularity"]["singular_points"] == np.flatnonzero(
            np.isinf(loads.torques).any(axis=1)).tolist()
    assert main(args) == 0
    text = capsys.readouterr().out
    assert text.count("singular at") == len(singular)
    assert not re.search(r"\b(inf|nan)\b", text, flags=re.IGNORECASE)


def test_the_chunks_do_not_change_the_forces(paper_short, monkeypatch) -> None:
    """Solved three schemes at a time (bounded memory), the forces are the same."""
    paper, q, times = paper_short
    schemes = default_candidates(paper, PAPER_DEFAULTS)
    payload, motors = Payload(mass_kg=20.0, wrench=(5.0, 0, 0, 0, 1.0, 0)), Motors(2.0, 0.01)
    whole = ChainDynamics(paper).scheme_dynamics(schemes, q, times, payload, motors)
    monkeypatch.setattr(dynamics_module, "CHUNK_ENTRIES", 3 * len(times) * 8 * 8)
    chunked = ChainDynamics(paper).scheme_dynamics(schemes, q, times, payload, motors)
    for a, b in zip(whole, chunked, strict=True):
        np.testing.assert_array_equal(a.torques, b.torques)
        assert a.singularity == b.singularity


def test_the_api_takes_joint_numbers_and_refuses_other_types(paper_short) -> None:
    paper, q, times = paper_short
    with pytest.raises(InvalidParameterError, match=r"Mechanism, got str .*get_mechanism"):
        ChainDynamics("paper")  # type: ignore[arg-type]
    chain = ChainDynamics(paper)
    scheme = default_candidates(paper, PAPER_DEFAULTS)[0]
    (by_object,) = chain.scheme_dynamics([scheme], q, times)
    (by_numbers,) = chain.scheme_dynamics([tuple(scheme.joints)], q, times)
    assert by_numbers.scheme == scheme
    np.testing.assert_array_equal(by_numbers.torques, by_object.torques)
    for bad, words in (([("a", "b")], "sequence of joint numbers"), ([3], "InputScheme or"),
                       ([(1.5, 2, 3, 4, 9, 10, 11, 14)], "joint numbers"), (scheme, "sequence")):
        with pytest.raises(InvalidInputError, match=words):
            chain.scheme_dynamics(bad, q, times)
    with pytest.raises(InvalidParameterError, match="payload must be a Payload"):
        chain.scheme_dynamics([scheme], q, times, payload=5.0)  # type: ignore[arg-type]
    with pytest.raises(InvalidParameterError, match="motors must be a Motors"):
        chain.scheme_dynamics([scheme], q, times, motors=3.0)  # type: ignore[arg-type]


@pytest.mark.parametrize(("values", "words"), [
    ({"mass_kg": 1e20}, "at most 1e+06 kg"), ({"mass_kg": 1e300}, "at most"),
    ({"rotor_inertia_kg_m2": 1e300}, "at most 1e+12 kg m^2"), ({"mass_kg": "3"}, "finite"),
])
def test_motors_are_bounded_as_payloads_are(values, words) -> None:
    with pytest.raises(InvalidParameterError, match=re.escape(words)):
        Motors(**values)


def test_at_the_bounds_the_forces_stay_finite(paper_short) -> None:
    """The largest motors and payload a user may give: finite forces, nothing overflows."""
    paper, q, times = paper_short
    assert MAX_MASS_KG == MAX_PAYLOAD_KG
    heaviest = Payload(mass_kg=MAX_PAYLOAD_KG, com_mm=(1e6, 1e6, 1e6),
                       inertia_kg_m2=np.eye(3) * MAX_INERTIA_KG_M2 / 2)
    (result,) = ChainDynamics(paper).scheme_dynamics(
        default_candidates(paper, PAPER_DEFAULTS)[:1], q, times, heaviest,
        Motors(mass_kg=MAX_MASS_KG, rotor_inertia_kg_m2=MAX_INERTIA_KG_M2))
    figures = [result.peak_torque, result.rms_torque, result.peak_power, result.energy_j]
    assert np.isfinite(figures).all() and result.peak_torque > 1e9


@pytest.mark.parametrize(("values", "words"), [
    ({"mass_kg": 1e300}, "above the bound of 1e+06 kg"),
    ({"mass_kg": 1.0, "inertia_kg_m2": np.eye(3) * 1e300}, "above the bound of 1e+12"),
    ({"mass_kg": 1.0, "com_mm": (0.0, 2e6, 0.0)}, "within 1e+06 mm"),
])
def test_a_body_beyond_the_bounds_is_refused(values, words) -> None:
    with pytest.raises(InvalidParameterError, match=re.escape(words)):
        LinkInertia(**values)
    assert LinkInertia(MAX_MASS_KG, inertia_kg_m2=np.eye(3) * MAX_INERTIA_KG_M2 / 2).mass_kg > 0


def _paper_with_urdf(tmp_path: Path, change) -> Path:
    """The paper mechanism file beside a copy of its URDF changed by ``change``."""
    data = resources.files("dualarm_opt") / "data"
    (tmp_path / "paper_arm.urdf").write_text(change((data / "paper_arm.urdf").read_text()))
    spec = tmp_path / "paper.toml"
    spec.write_text((data / "paper.toml").read_text())
    return spec


FIRST_INERTIAL = '<mass value="7.87968"/>'
URDF_CHANGES = [
    ("huge-mass", lambda t: t.replace(FIRST_INERTIAL, '<mass value="1e300"/>', 1),
     "above the bound of 1e+06 kg"),
    ("massless-tensor", lambda t: t.replace(FIRST_INERTIAL, '<mass value="0"/>', 1),
     "a body without mass has no rotational inertia"),
    ("second-inertial", lambda t: t.replace(
        "</inertial>", '</inertial>\n    <inertial><mass value="-1"/><inertia ixx="0" ixy="0" '
        'ixz="0" iyy="0" iyz="0" izz="0"/></inertial>', 1), "2 <inertial> elements"),
]


@pytest.mark.parametrize(("change", "words"), [c[1:] for c in URDF_CHANGES],
                         ids=[c[0] for c in URDF_CHANGES])
def test_a_urdf_inertial_beyond_the_bounds_is_one_line_naming_the_link(
        capsys, tmp_path, change, words) -> None:
    spec = _paper_with_urdf(tmp_path, change)
    with pytest.raises(MechanismFileError, match=re.escape(words)) as info:
        get_mechanism(str(spec))
    assert "paper_arm.urdf" in str(info.value) and "link 'link_t2'" in str(info.value)
    code = main(["dynamics", "--mechanism", str(spec)])
    out, err = capsys.readouterr()
    assert code == 2 and out == "" and len(err.strip().splitlines()) == 1 and words in err


@pytest.mark.parametrize(("args", "words"), [
    (["--motor-mass-kg", "1e20"], "argument --motor-mass-kg: must be at most 1e+06 kg"),
    (["--motor-mass-kg", "1e300"], "must be at most 1e+06 kg"),
    (["--rotor-inertia-kg-m2", "1e300"], "must be at most 1e+12 kg m^2"),
    (["--motor-mass-kg", "-1e-3"], "must be a finite number >= 0"),
    (["--payload-kg", "5", "--payload-inertia-kg-m2", "1e300,1e300,1e300"],
     "--payload-inertia-kg-m2: inertia_kg_m2 has an entry of 1e+300 kg m^2, above the bound"),
    (["--payload-kg", "0", "--payload-inertia-kg-m2", "100,100,100"],
     "--payload-inertia-kg-m2 needs a mass: with --payload-kg 0"),
    (["--payload-kg", "5", "--payload-inertia-kg-m2", "-1,1,1"],
     "--payload-inertia-kg-m2: inertia_kg_m2 is not positive semi-definite: its principal "
     "moments are -1, 1, 1"),
    (["--payload-kg", "5", "--payload-com-mm", "-2e6,0,0"], "--payload-com-mm: "),
    (["--scheme", ""], "--scheme is empty: it needs the 8 actuated joint numbers of one scheme"),
    (["--scheme", " , "], "--scheme is empty"),
    (["--mechanism", "stewart"], "stewart has 44,868 candidate schemes, more than the 5,000"),
])
def test_hostile_dynamics_options_are_one_line_and_exit_2(capsys, tmp_path, args, words) -> None:
    out = tmp_path / "tau.csv"
    one = [] if "--scheme" in args or "--mechanism" in args else ["--scheme", "1 2 3 4 9 10 11 14"]
    try:
        code = main(["dynamics", "--out", str(out), *one, *args])
    except SystemExit as exc:  # argparse's own errors
        code = exc.code
    stdout, err = capsys.readouterr()
    assert code == 2 and stdout == "" and len(err.strip().splitlines()) == 1
    assert words in err and "expected one argument" not in err
    assert not out.exists()


@pytest.mark.parametrize("text", ["-1,1,1", "-2", "-1e-3", "-.5,0,1e3", "-inf", "-1,nan,2"])
def test_negative_numbers_and_lists_are_values_not_options(text) -> None:
    assert NEGATIVE_NUMBERS.match(text)
    args = build_parser().parse_args(["dynamics", "--payload-com-mm", text])
    assert args.payload_com_mm == text
    for option in ("--payload-kg", "-h", "--scheme"):
        assert not NEGATIVE_NUMBERS.match(option)


def test_the_warning_counts_near_singular_schemes() -> None:
    paper = get_mechanism("paper")
    a, b = default_candidates(paper, PAPER_DEFAULTS)[:2]
    near = SchemeDynamics(a, np.linspace(0, 1, 5), np.ones((5, 8)), np.ones((5, 8)),
                          PathSingularity(1e-4, 2, (1, 2)))
    far = SchemeDynamics(b, np.linspace(0, 1, 5), np.ones((5, 8)), np.ones((5, 8)),
                         PathSingularity(0.1, 0))
    assert singularity_warning([far]) is None
    line = singularity_warning([near, far])
    assert line is not None
    assert f"1 more come within a margin of {NEAR_SINGULARITY_MARGIN:g}" in line
