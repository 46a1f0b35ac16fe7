"""Bad input: one line and exit 2 on the CLI, a library exception naming the argument in the API.

The CLI table runs each case in-process and asserts exit code 2, exactly one
line on stderr, no traceback and a message that names the problem; the API
table asserts a :class:`DualArmOptError` subclass whose message names the
argument. A hypothesis fuzz test feeds the two file loaders random bytes and
random JSON: each refuses with a library exception or returns what the file says.
"""

from __future__ import annotations

import csv
import json
import os
import string
from pathlib import Path

import numpy as np
import pytest
from cli_run import cli
from hypothesis import event, example, given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import dualarm_opt.paper.study
from dualarm_opt import (
    DualArmOptError,
    RobotParameters,
    check_schemes_along,
    load_trajectory,
    make_limb_solvers,
    paper_mechanism,
    paper_trajectory,
    run_paper_study,
    scheme_for,
    select_scheme,
    solve_trajectory,
)
from dualarm_opt.exceptions import InputFileError, InvalidInputError, InvalidParameterError
from dualarm_opt.mechanism import Limb, Mechanism
from dualarm_opt.mechanism.visual_source import VisualSource
from dualarm_opt.physics.statics import Payload
from dualarm_opt.solvers.solve_rate import measure_solve_rate
from dualarm_opt.sweep import load_sweep_spec, run_sweep
from dualarm_opt.trajectory import arc

ZERO_CONFIGURATION = json.dumps({"q": [0] * 14})
THREE_POINTS = "x,y,z\n3000,400,0\n2990,450,0\n2980,500,0\n"
SWEEP = ('mechanism = "paper"\ntrajectories = ["z0"]\nsolvers = ["ipopt"]\nseeds = [0]\n'
         'criteria = ["q_paper"]\n')


# (id, files to create {name: bytes}, argv with {tmp} for the folder, words the message has)
BAD_CLI = [
    ("csv-not-utf8", {"t.csv": b"x,y,z\n\x80,0,0\n"}, ["ik", "--trajectory", "{tmp}/t.csv"],
     "not UTF-8"),
    ("csv-field-too-long", {"t.csv": b'x,y,z\n"' + b"1" * 200_000 + b'",0,0\n'},
     ["ik", "--trajectory", "{tmp}/t.csv"], "field limit"),
    ("csv-bom-bad-header", {"t.csv": "\ufeffa,b,c\n1,2,3\n".encode()},
     ["ik", "--trajectory", "{tmp}/t.csv"], "got a,b,c"),
    ("csv-extra-values", {"t.csv": b"x,y,z\n1,2,3,4\n5,6,7\n8,9,1\n"},
     ["ik", "--trajectory", "{tmp}/t.csv"], "line 2: 4 values"),
    ("json-huge-integer", {"t.json": b'{"points": [[1' + b"0" * 400 + b", 0, 0]]}"},
     ["ik", "--trajectory", "{tmp}/t.json"], "too large"),
    ("json-deep", {"t.json": b'{"points": ' + b"[" * 100_000 + b"]" * 100_000 + b"}"},
     ["ik", "--trajectory", "{tmp}/t.json"], "nested too deeply"),
    ("json-strings", {"t.json": b'{"points": [["1", "2", "3"], [4, 5, 6], [7, 8, 9]]}'},
     ["ik", "--trajectory", "{tmp}/t.json"], "must hold numbers"),
    ("json-booleans", {"t.json": b'{"points": [[true, 2, 3], [4, 5, 6], [7, 8, 9]]}'},
     ["ik", "--trajectory", "{tmp}/t.json"], "must hold numbers"),
    ("config-huge-integer", {"q.json": b'{"q": [1' + b"0" * 400 + b"]}"},
     ["schemes", "--configuration", "{tmp}/q.json"], "too large"),
    ("config-deep", {"q.json": b'{"q": ' + b"[" * 100_000 + b"]" * 100_000 + b"}"},
     ["schemes", "--configuration", "{tmp}/q.json"], "nested too deeply"),
    ("config-strings", {"q.json": json.dumps({"q": ["0"] * 14}).encode()},
     ["schemes", "--configuration", "{tmp}/q.json"], "must hold numbers"),
    ("seeds-huge", {}, ["select", "--seeds", "1000000000000"], "between 1 and 10000"),
    ("seeds-zero", {}, ["paper", "--seeds", "0", "--out", "{tmp}/r"], "between 1 and 10000"),
    ("seed-negative", {}, ["ik", "--seed", "-1"], "must be >= 0, got -1"),
    ("workers-zero", {}, ["select", "--workers", "0"], "must be >= 1, got 0"),
    ("draw-limbs-output-frame", {}, ["draw", "--output-frame", "x", "--out", "{tmp}/d.png"],
     "--output-frame applies to a robot folder"),
    ("per-limb-3", {}, ["schemes", "--per-limb", "3"], "allows no balanced scheme"),
    ("per-limb-8", {}, ["schemes", "--per-limb", "8"], "allows no balanced scheme"),
    ("per-limb-5-4", {}, ["schemes", "--per-limb", "5,4"], "sum to the mobility 8, e.g. 4,4"),
    ("per-limb-text", {}, ["schemes", "--per-limb", "four"], "a count or comma-separated"),
    ("per-limb-too-many-for-a-limb", {}, ["schemes", "--per-limb", "8,0"],
     "limb 1 has 7 independent joints"),
    ("per-limb-three-counts", {}, ["schemes", "--per-limb", "4,4,0"], "3 counts for 2 limbs"),
    ("out-name-too-long", {}, ["ik", "--out", "{tmp}/" + "a" * 300 + ".csv"], "too long"),
    ("out-empty", {}, ["ik", "--out", ""], "output file name is empty"),
    ("out-parent-is-a-file", {"f": b""}, ["ik", "--out", "{tmp}/f/q.csv"], "it is a file"),
    ("configuration-q-and-limbs", {"q.json": b'{"q": [0], "limbs": {}}'},
     ["schemes", "--configuration", "{tmp}/q.json"], "'q' or 'limbs', not both"),
    ("min-score-too-high", {}, ["schemes", "--min-score", "57"], "largest score"),
    ("select-three-points", {"t.csv": THREE_POINTS.encode()},
     ["select", "--trajectory", "{tmp}/t.csv", "--solvers", "ipopt"], "at least 4"),
    *[(f"duration-{case}", {}, [command, "--duration-s", value],
       f"argument --duration-s: {words}")
      for case, command, value, words in [
          ("zero", "ik", "0", "the value must be a finite number > 0, got 0.0"),
          ("negative", "select", "-1", "the value must be a finite number > 0, got -1.0"),
          ("nan", "ik", "nan", "the value must be a finite number > 0, got nan"),
          ("inf", "select", "inf", "the value must be a finite number > 0, got inf"),
          ("text", "ik", "ten", "not a number: 'ten'"),
      ]],
    ("pso-tolerance-zero", {}, ["select", "--pso-tolerance-mm", "0"],
     "argument --pso-tolerance-mm: the value must be a finite number > 0, got 0.0"),
    ("csv-times-not-increasing", {"t.csv": b"x,y,z,t_s\n3000,400,0,0\n2990,450,0,2\n"
                                  b"2980,500,0,2\n"},
     ["ik", "--trajectory", "{tmp}/t.csv"], "t.csv, line 4: t_s (2 s) is not after the one "
     "before (2 s); times must increase strictly"),
    ("csv-times-nan", {"t.csv": b"x,y,z,t_s\n3000,400,0,0\n2990,450,0,nan\n2980,500,0,2\n"},
     ["select", "--trajectory", "{tmp}/t.csv"], "t.csv, line 3: t_s is nan"),
    ("json-times-count", {"t.json": b'{"points": [[3000, 400, 0], [2990, 450, 0], '
                                    b'[2980, 500, 0]], "t_s": [0, 1]}'},
     ["ik", "--trajectory", "{tmp}/t.json"], "t.json: 2 times for 3 points"),
    ("duration-on-a-dwell", {"t.csv": b"x,y,z,t_s\n3000,400,0,0\n2990,450,0,1\n"
                             b"2990,450,0,2\n2980,500,0,3\n"},
     ["select", "--trajectory", "{tmp}/t.csv", "--duration-s", "9", "--solvers", "ipopt"],
     "points 1 and 2 have the same centre"),
    ("sweep-duration-zero", {"s.toml": ("duration_s = 0\n" + SWEEP).encode()},
     ["sweep", "{tmp}/s.toml", "--out", "{tmp}/o"], "duration_s must be a finite number > 0"),
    ("sweep-duration-on-a-dwell", {
        "t.csv": b"x,y,z,t_s\n3000,400,0,0\n2990,450,0,1\n2990,450,0,2\n2980,500,0,3\n",
        "s.toml": ("duration_s = 9.0\n" + SWEEP.replace('["z0"]', '["t.csv"]')).encode()},
     ["sweep", "{tmp}/s.toml", "--out", "{tmp}/o"],
     "trajectories[0]: duration_s: trajectory 't': points 1 and 2 have the same centre"),
    ("ik-out-exists", {"q.csv": b"old"}, ["ik", "--out", "{tmp}/q.csv"], "--force"),
    ("ik-out-is-folder", {"d/keep": b""}, ["ik", "--out", "{tmp}/d"], "is a folder"),
    ("ik-out-no-folder", {}, ["ik", "--out", "{tmp}/missing/q.csv"], "does not exist"),
    ("paper-report-is-folder", {"r/report.md/x": b""}, ["paper", "--out", "{tmp}/r"],
     "report.md: it is a folder"),
    ("paper-table2-is-folder", {"r/table2.csv/x": b""}, ["paper", "--out", "{tmp}/r"],
     "table2.csv: it is a folder"),
    ("paper-foreign-folder", {"r/notes.txt": b"mine"}, ["paper", "--out", "{tmp}/r"],
     "does not write"),
    ("paper-out-is-file", {"r": b""}, ["paper", "--out", "{tmp}/r"], "a file of that name"),
    ("sweep-workers-10000", {"s.toml": SWEEP.encode()},
     ["sweep", "{tmp}/s.toml", "--out", "{tmp}/o", "--workers", "10000"],
     "workers must be at most"),
    ("sweep-100000-axis-values", {"s.toml": (SWEEP + "[axes]\nl3_mm = [" + ", ".join(
        str(200.0 + k / 1000) for k in range(100_000)) + "]\n").encode()},
     ["sweep", "{tmp}/s.toml", "--out", "{tmp}/o"], "at most 10,000"),
    ("sweep-10000-squared-tasks", {"s.toml": (SWEEP + "[axes]\n"
                                             "l3_mm = { start = 200, stop = 300, num = 10000 }\n"
                                             "l2_mm = { start = 150, stop = 200, num = 10000 }\n"
                                             ).encode()},
     ["sweep", "{tmp}/s.toml", "--out", "{tmp}/o"], "100,000,000 tasks; at most 10,000"),
    ("sweep-arc-1e9-points", {"s.toml": SWEEP.replace(
        'trajectories = ["z0"]',
        'trajectories = [{ builder = "arc", n_points = 1000000000 }]').encode()},
     ["sweep", "{tmp}/s.toml", "--out", "{tmp}/o"], "at most 100,000"),
    ("sweep-arc-angle-text", {"s.toml": SWEEP.replace(
        'trajectories = ["z0"]', 'trajectories = [{ builder = "arc", angle_rad = "x" }]').encode()},
     ["sweep", "{tmp}/s.toml", "--out", "{tmp}/o"], "trajectories[0]: angle_rad must be a finite"),
    ("sweep-negative-particles", {"s.toml": SWEEP.replace('["ipopt"]', '["pso"]').encode()
                                  + b"[solver_options.pso]\nn_particles = -5\n"},
     ["sweep", "{tmp}/s.toml", "--out", "{tmp}/o"], "solver_options.pso: n_particles must be"),
    ("sweep-length-1e308", {"s.toml": (SWEEP + "[axes]\nl3_mm = [1e308]\n").encode()},
     ["sweep", "{tmp}/s.toml", "--out", "{tmp}/o"], "l3_mm must lie within 1e+06 mm"),
    ("sweep-payload-key-named", {"s.toml": SWEEP.replace("criteria", "payload_kg = -1.0\ncriteria")
                                 .encode()},
     ["sweep", "{tmp}/s.toml", "--out", "{tmp}/o"], "payload_kg must be a mass"),
    ("sweep-zero-payload-on-axis", {"s.toml": SWEEP.replace('["q_paper"]', '["peak_torque"]')
                                    .encode() + b"[axes]\npayload_kg = [0.0, 10.0]\n"},
     ["sweep", "{tmp}/s.toml", "--out", "{tmp}/o"], "payload_kg: criterion 'peak_torque' needs"),
    ("sweep-solver-refuses-the-mechanism", {"s.toml": SWEEP.replace('"paper"', '"stewart"')
        .replace('["z0"]', '["stewart-lift"]').replace('["ipopt"]', '["analytic"]').encode()},
     ["sweep", "{tmp}/s.toml", "--out", "{tmp}/o"], "solvers: analytic: the analytic solver"),
    ("sweep-spec-is-folder", {"s.toml/x": b""}, ["sweep", "{tmp}/s.toml", "--out", "{tmp}/o"],
     "is a folder"),
    ("statics-payload-1e308", {}, ["statics", "--payload-kg", "1e308"], "mass from 0 to"),
    ("select-zero-payload", {}, ["select", "--solvers", "ipopt", "--criteria", "peak_torque",
                                 "--payload-kg", "0"], "needs a payload that loads"),
    ("solve-rate-1e9", {}, ["solve-rate", "--n", "1000000000"], "between 1 and 1000000"),
    # The dual Panda's file without its homes, a [platform] table appended (issue 20, item 3).
    *[(f"home-{case}", {
        "panda_arm.urdf": (Path(dualarm_opt.__file__).parent / "data" / "panda_arm.urdf")
        .read_bytes(),
        "m.toml": ("\n".join(line for line in (Path(dualarm_opt.__file__).parent / "data"
                                              / "dual_panda.toml").read_text().splitlines()
                             if not line.startswith("home = ")) + "\n" + platform).encode()},
       [command, "--mechanism", "{tmp}/m.toml"], words)
      for case, platform, command, words in [
          ("platform-unknown-key", "[platform]\nhome_xyz = [0.5, 0, 0.4]\nhome_pos = [0, 0]\n",
           "home", "platform: unknown key 'home_pos'; keys: home_rpy, home_xyz"),
          ("platform-nan", "[platform]\nhome_xyz = [0.5, nan, 0.4]\n", "home",
           "platform.home_xyz must be a list of 3 finite numbers"),
          ("platform-inf-rpy", "[platform]\nhome_xyz = [0.5, 0, 0.4]\nhome_rpy = [0, inf, 0]\n",
           "home", "platform.home_rpy must be a list of 3 finite numbers"),
          ("platform-two-values", "[platform]\nhome_xyz = [0.5, 0.4]\n", "home",
           "platform.home_xyz must be a list of 3 finite numbers"),
          ("platform-no-xyz", "[platform]\nhome_rpy = [0, 0, 0]\n", "home",
           "platform.home_xyz is missing"),
          ("unreachable", "[platform]\nhome_xyz = [3.0, 0, 0.4]\n", "home",
           "limb 'left' of mechanism 'dual-panda' cannot reach its grasp"),
          ("unreachable-schemes", "[platform]\nhome_xyz = [3.0, 0, 0.4]\n", "schemes",
           "cannot reach its grasp of the platform pose"),
          ("neither", "", "home", "has neither limb homes nor a platform pose: add"),
      ]],
]


@pytest.mark.parametrize(("files", "argv", "words"), [c[1:] for c in BAD_CLI],
                         ids=[c[0] for c in BAD_CLI])
def test_cli_bad_input_is_one_line_exit_2(capsys, tmp_path, monkeypatch, files, argv,
                                          words) -> None:
    for name, content in files.items():
        path = tmp_path / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(content)

    def no_solving(*args, **kwargs):
        raise AssertionError("solved before checking the input")

    monkeypatch.setattr(dualarm_opt.paper.study, "select_schemes", no_solving)
    code, out, err = cli(capsys, [a.replace("{tmp}", str(tmp_path)) for a in argv])
    assert code == 2, err
    assert err.count("\n") == 1, err
    assert "Traceback" not in err and "\ufeff" not in err
    assert words in err
    assert out == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        {Path(n).parts[0] for n in files})  # nothing written, no temporary folder left


def _sys_is_read_only() -> bool:
    try:
        os.mkdir("/sys/dualarm-probe")
    except OSError:
        return Path("/sys").is_dir()
    os.rmdir("/sys/dualarm-probe")
    return False


@pytest.mark.skipif(not _sys_is_read_only(), reason="needs a folder that even root cannot write")
def test_paper_out_in_read_only_folder(capsys) -> None:
    code, _, err = cli(capsys, ["paper", "--out", "/sys/dualarm-results"])
    assert code == 2 and err.count("\n") == 1 and "cannot write into /sys" in err


@pytest.mark.skipif(os.getuid() == 0, reason="root writes into read-only folders")
def test_paper_out_in_chmod_read_only_folder(capsys, tmp_path) -> None:
    tmp_path.chmod(0o555)
    try:
        code, _, err = cli(capsys, ["paper", "--out", str(tmp_path / "r")])
    finally:
        tmp_path.chmod(0o755)
    assert code == 2 and "cannot write into" in err


def test_bom_is_accepted(capsys, tmp_path) -> None:
    path = tmp_path / "t.csv"
    path.write_bytes("\ufeffx,y,z\n3000,400,0\n2990,450,0\n2980,500,0\n".encode())
    code, out, _ = cli(capsys, ["ik", "--trajectory", str(path)])
    assert code == 0 and "3 points" in out


def test_configuration_without_rank_6_sets(capsys, tmp_path, paper) -> None:
    path = tmp_path / "q.json"
    path.write_text(ZERO_CONFIGURATION)
    result = dualarm_opt.enumerate_schemes(paper, np.zeros(14), per_limb=4)  # its mobility there: 9
    assert (result.valid_count, result.valid, result.balanced) == (0, (), ())
    assert result.n_subsets == 3003 and result.conditioning == {}
    code, out, err = cli(capsys, ["schemes", "--configuration", str(path)])
    assert code == 2 and out == "" and "does not close the loop" in err  # the CLI checks it


def _api_cases(robot: Mechanism):
    solvers = make_limb_solvers("ipopt", robot)
    solver = solvers.solvers[0]
    trajectory = paper_trajectory("z0")
    candidate = scheme_for(robot, (1, 2, 3, 4, 9, 10, 11, 14))
    p, r = np.zeros((1, 3)), np.eye(3)[None]
    return [
        ("parameters", lambda: paper_mechanism("abc")),
        ("visuals must list the URDF's links",
         lambda: Limb("a", robot.limbs[0].joints, np.eye(4), np.eye(4),
                      visuals=VisualSource(Path("a.urdf")))),
        ("l1_mm", lambda: RobotParameters(l1_mm=True)),
        ("upper_limits_rad", lambda: RobotParameters(upper_limits_rad=(1.0,) * 6)),
        ("seed", lambda: solve_trajectory(solvers, trajectory, seed=-1)),
        ("seed", lambda: solve_trajectory(solvers, trajectory, seed=1.5)),
        ("seed", lambda: select_scheme(robot, trajectory, solvers=("ipopt",), seeds=(0, -2))),
        ("repeated seed", lambda: select_scheme(robot, trajectory, solvers=("ipopt",),
                                                seeds=(1, 1))),
        ("workers", lambda: select_scheme(robot, trajectory, solvers=("ipopt",), workers=1.5)),
        ("workers", lambda: select_scheme(robot, trajectory, solvers=("ipopt",), workers=0)),
        ("workers", lambda: run_paper_study(workers="2")),
        ("'foo'", lambda: make_limb_solvers("ipopt", robot, foo=1)),
        ("max_iter", lambda: make_limb_solvers("ipopt", robot, max_iter=-1)),
        ("tol", lambda: make_limb_solvers("ipopt", robot, tol=-1e-9)),
        ("init_spread", lambda: make_limb_solvers("pso", robot, init_spread=-0.1)),
        ("alpha", lambda: make_limb_solvers("pso", robot, alpha=float("inf"))),
        ("QP back-end", lambda: make_limb_solvers("qp", robot, solver="NOSUCH")),
        ("at least one target", lambda: solver.solve_many(np.zeros((0, 3)), np.zeros((0, 3, 3)),
                                                          np.zeros((0, 7)))),
        ("one seed per target", lambda: solver.solve_many(p, r, robot.home_configuration[None, :7],
                                                          seeds=[0, 1])),
        ("at least one configuration", lambda: check_schemes_along(robot, [candidate],
                                                                   np.zeros((0, 14)))),
        ("candidates", lambda: select_scheme(robot, trajectory, solvers=("ipopt",), candidates=[])),
        ("listed twice", lambda: select_scheme(robot, trajectory, solvers=("ipopt",),
                                               candidates=[candidate, candidate])),
        ("named twice", lambda: select_scheme(robot, trajectory, solvers=("ipopt", "ipopt"))),
        ("'bar'", lambda: select_scheme(robot, trajectory, solvers=("ipopt",),
                                        solver_options={"ipopt": {"bar": 1}})),
        ("per-limb", lambda: dualarm_opt.enumerate_schemes(robot, np.zeros(14), per_limb=5)),
        ("trajectory must be a Trajectory", lambda: select_scheme(robot, None, solvers=("ipopt",))),
        ("path must be the path", lambda: load_sweep_spec(None)),
        ("spec must be", lambda: run_sweep(3.0)),
        ("at most 100,000", lambda: arc(n_points=10**9)),
        ("angle_rad", lambda: arc(angle_rad="x")),
        ("n_particles must be at most", lambda: make_limb_solvers("pso", robot,
                                                                  n_particles=10**9)),
        ("workers must be at most", lambda: select_scheme(robot, trajectory, solvers=("ipopt",),
                                                          workers=10_000)),
        ("mass_kg", lambda: Payload(mass_kg=1e308)),
        ("com_mm", lambda: Payload(mass_kg=1.0, com_mm=(1e308, 0, 0))),
        ("needs a payload that loads", lambda: select_scheme(
            robot, trajectory, solvers=("ipopt",), criteria=("peak_torque",), payload=Payload())),
        ("n must be at most", lambda: measure_solve_rate(robot, lambda m: solver, n=10**9)),
        ("get_mechanism\\('paper'\\)", lambda: dualarm_opt.mobility("paper")),
        ("mechanism must be a Mechanism, got NoneType",
         lambda: dualarm_opt.enumerate_schemes(None, np.zeros(14))),
        ("mechanism must be a Mechanism", lambda: select_scheme("paper", trajectory)),
    ]


@pytest.mark.parametrize("index", range(39))
def test_api_bad_arguments_raise_library_errors(paper, index) -> None:
    word, call = _api_cases(paper)[index]
    with pytest.raises(DualArmOptError, match=word):
        call()


def test_api_case_count(paper) -> None:
    assert len(_api_cases(paper)) == 39


def test_numpy_lengths_and_list_limits_are_accepted() -> None:
    lower = list(RobotParameters().lower_limits_rad)
    params = RobotParameters(l1_mm=np.int64(1200), m_mm=np.float32(200.0), lower_limits_rad=lower)
    assert isinstance(params.l1_mm, float) and params.l1_mm == 1200.0
    assert params.lower_limits_rad == tuple(lower)
    hash(params)  # the worker pool keys solvers by parameters
    trajectory = paper_trajectory("z0")
    short = dualarm_opt.from_poses(trajectory.centres_mm[:5])
    mechanism = paper_mechanism(params)
    result = select_scheme(mechanism, short, solvers=("ipopt", "qp"), workers=2,
                           candidates=[scheme_for(mechanism, (1, 2, 3, 4, 9, 10, 11, 14))])
    assert result.selections["ipopt"].ik.all_success


def test_candidates_checked_before_solving(paper, monkeypatch) -> None:
    monkeypatch.setattr(dualarm_opt.selection.select, "solve_jobs",
                        lambda *a, **k: pytest.fail("solved before checking"))
    with pytest.raises(InvalidInputError, match="at least one candidate"):
        select_scheme(paper, paper_trajectory("z0"), solvers=("ipopt",), candidates=[])
    with pytest.raises(InvalidParameterError, match="unknown option"):
        select_scheme(paper, paper_trajectory("z0"), solvers=("pso",),
                      solver_options={"pso": {"x": 1}})


TEXT = st.text(alphabet=string.printable + "\ufeff\x80é", max_size=200)
JSON = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats(allow_nan=True) | st.text(max_size=5),
    lambda children: st.lists(children, max_size=5) | st.dictionaries(
        st.sampled_from(["q", "points", "rotvecs", "t_s", "limbs", "x"]), children, max_size=3),
    max_leaves=30,
)
#: A trajectory file's columns (found by name) and one the format does not have.
COLUMNS = ("x", "y", "z", "rx", "ry", "rz", "t_s", "w")
COORDINATE = st.floats(-2000, 2000) | st.integers(-5, 5)
JUNK = st.sampled_from(["", "nan", "inf", "-inf", "1e400", "abc", " 7 ", "1_0", "0x1", "1,5"])


@st.composite
def _csv_files(draw) -> bytes:
    """CSV trajectories that are often valid: known columns in any order, a few rows, defects."""
    if draw(st.booleans()):
        columns = draw(st.permutations(draw(st.sampled_from(
            [COLUMNS[:3], COLUMNS[:6], (*COLUMNS[:3], "t_s"), COLUMNS[:7]]))))
    else:
        columns = draw(st.lists(st.sampled_from(COLUMNS), min_size=1, max_size=8))
    n = draw(st.integers(0, 6))
    values = {}
    for name in dict.fromkeys(columns):
        if name == "t_s":  # increasing times, mostly
            steps = draw(st.lists(st.floats(0.01, 10) | st.floats(-1, 1), min_size=n, max_size=n))
            values[name] = [repr(t) for t in np.cumsum(steps)]
        else:
            scale = 1.0 if name in ("rx", "ry", "rz") else 100.0
            values[name] = [repr(scale * v / 1000) if isinstance(v, float) else str(v)
                            for v in draw(st.lists(COORDINATE, min_size=n, max_size=n))]
    rows = [[values[name][i] for name in columns] for i in range(n)]
    if rows and draw(st.booleans()):  # one defect: a junk cell, or a row too short or long
        row = draw(st.sampled_from(rows))
        if draw(st.booleans()):
            row[draw(st.integers(0, len(row) - 1))] = draw(JUNK)
        else:
            row.append("1") if draw(st.booleans()) else row.pop()
    header = ",".join(f" {c}" if draw(st.booleans()) else c for c in columns)
    text = "\n".join([header, *(",".join(row) for row in rows)]) + draw(st.sampled_from(
        ["", "\n", "\n\n", "\r\n"]))
    return draw(st.sampled_from([b"", b"\xef\xbb\xbf"])) + text.encode()


@st.composite
def _json_files(draw, limbs: tuple[tuple[str, int], ...]) -> object:
    """Trajectory and configuration JSON that is often valid, with lengths and keys a little off."""
    def numbers(n: int, values=COORDINATE):  # n values mostly, one fewer or one more
        return st.sampled_from([n, n, n, n, n - 1, n + 1]).flatmap(
            lambda k: st.lists(values, min_size=k, max_size=k))

    kind = draw(st.sampled_from(["points", "q", "limbs"]))
    if kind == "points":
        n = draw(st.integers(0, 6))
        value = {"points": draw(st.lists(numbers(3), min_size=n, max_size=n))}
        if draw(st.booleans()):
            value["rotvecs"] = draw(st.lists(numbers(3, st.floats(-3, 3)), min_size=n, max_size=n))
        if draw(st.booleans()):
            value["t_s"] = list(np.cumsum(draw(st.lists(st.floats(0.01, 10) | st.floats(-1, 1),
                                                        min_size=n, max_size=n))))
        return value
    size = sum(k for _, k in limbs)
    if kind == "q":
        return {"q": draw(numbers(size, st.floats(-3, 3)))}
    names = draw(st.lists(st.sampled_from([*(name for name, _ in limbs), "arm9"]), min_size=1,
                          max_size=3, unique=True))
    return {"limbs": {name: draw(numbers(dict(limbs).get(name, 7), st.floats(-3, 3)))
                      for name in names}}


def _csv_says(data: bytes) -> dict[str, np.ndarray]:
    """The columns of a CSV trajectory by name, read here as the format says (no checks)."""
    rows = [row for row in csv.reader(data.decode("utf-8-sig").splitlines()) if row]
    header = [name.strip() for name in rows[0]]
    return {name: np.array([float(row[header.index(name)]) for row in rows[1:]])
            for name in header if name in COLUMNS[:7]}


def _json_says(data: bytes) -> dict[str, np.ndarray]:
    """The points, rotation vectors and times of a JSON trajectory, read as the format says."""
    value = json.loads(data.decode("utf-8-sig"))
    points = np.array(value["points"], dtype=float)
    said = {"x": points[:, 0], "y": points[:, 1], "z": points[:, 2]}
    if value.get("rotvecs") is not None:
        rotvecs = np.array(value["rotvecs"], dtype=float)
        said |= {"rx": rotvecs[:, 0], "ry": rotvecs[:, 1], "rz": rotvecs[:, 2]}
    if value.get("t_s") is not None:
        said["t_s"] = np.array(value["t_s"], dtype=float)
    return said


def _loads_what_it_says(path: Path, paper) -> bool:
    """Both loaders on one file: each refuses with a library error or returns what the file says.

    The expected values are read here from the file's bytes as the formats are
    documented (CSV columns by name, JSON keys), not by the loaders' code.
    Returns whether either loader accepted the file.
    """
    accepted = False
    try:
        trajectory = load_trajectory(path)
    except DualArmOptError:
        pass
    else:
        accepted = True
        said = (_csv_says if path.suffix == ".csv" else _json_says)(path.read_bytes())
        assert trajectory.name == path.stem
        assert np.array_equal(trajectory.centres_mm, np.column_stack([said[c] for c in "xyz"]))
        if "rx" in said:
            rotvecs = np.column_stack([said[c] for c in ("rx", "ry", "rz")])
            expected = Rotation.from_rotvec(rotvecs).as_matrix()
        else:
            expected = np.broadcast_to(np.eye(3), trajectory.rotations.shape)
        assert np.allclose(trajectory.rotations, expected, rtol=0, atol=1e-9)
        if "t_s" in said:
            assert trajectory.explicit_times_s is not None
            assert np.array_equal(trajectory.explicit_times_s, said["t_s"])
        else:
            assert trajectory.explicit_times_s is None
    try:
        q = paper.load_configuration(path)
    except DualArmOptError:
        pass
    else:
        accepted = True
        value = json.loads(path.read_bytes().decode("utf-8-sig"))
        parts = ([value["q"]] if "q" in value else
                 [value["limbs"][limb.name] for limb in paper.limbs])
        assert np.array_equal(q, np.concatenate([np.array(p, dtype=float) for p in parts]))
    return accepted


@settings(max_examples=150)
@given(file=st.tuples(st.binary(max_size=300) | TEXT.map(str.encode),
                      st.sampled_from([".csv", ".json"])) | st.tuples(_csv_files(),
                                                                      st.just(".csv")))
@example(file=(b"x,y,z,t_s\n", ".csv"))  # found by the fuzz: times of no points (a traceback)
def test_fuzz_loaders_with_random_bytes(tmp_path_factory, paper, file) -> None:
    data, suffix = file
    path = tmp_path_factory.mktemp("fuzz") / f"f{suffix}"
    path.write_bytes(data)
    event("accepted" if _loads_what_it_says(path, paper) else "refused")


@settings(max_examples=150)
@given(value=JSON | _json_files((("arm1", 7), ("arm2", 7))))
def test_fuzz_loaders_with_random_json(tmp_path_factory, paper, value) -> None:
    assert [(limb.name, limb.n_independent) for limb in paper.limbs] == [("arm1", 7), ("arm2", 7)]
    path = tmp_path_factory.mktemp("fuzz") / "f.json"
    path.write_text(json.dumps(value))
    event("accepted" if _loads_what_it_says(path, paper) else "refused")


def test_input_file_errors_are_input_file_errors(tmp_path) -> None:
    path = tmp_path / "t.csv"
    path.write_bytes(b"x,y,z\n\x80,0,0\n")
    with pytest.raises(InputFileError, match="not UTF-8"):
        load_trajectory(path)
