"""Trajectory input (issue 34): CSV columns by name, sizes before parsing, bounded times.

Every refusal is one line naming the file and line (or key, point, option);
on the command line it is one line on stderr and exit code 2.
"""

from __future__ import annotations

import itertools
import json
import time
from pathlib import Path

import numpy as np
import pytest
from cli_run import cli

import dualarm_opt
import dualarm_opt.trajectory.file as trajectory_file
from dualarm_opt.exceptions import (
    DualArmOptError,
    InputFileError,
    InvalidInputError,
    InvalidParameterError,
)
from dualarm_opt.paper.trajectories import paper_trajectory
from dualarm_opt.timing import retimed
from dualarm_opt.trajectory import (
    MAX_COORDINATE_MM,
    MAX_DURATION_S,
    MAX_FILE_BYTES,
    MAX_POINTS,
    MAX_ROTATION_VECTOR_RAD,
    MIN_TIME_STEP_S,
    check_duration,
    from_poses,
    load_trajectory,
)

COLUMNS = ("x", "y", "z", "rx", "ry", "rz", "t_s")


def one_line_exit_2(capsys, argv: list[str]) -> str:
    """The one stderr line of a refused command (asserted: exit 2, one line, no output)."""
    code, out, err = cli(capsys, argv)
    assert code == 2, err
    assert out == "" and len(err.strip().splitlines()) == 1, err
    assert "Traceback" not in err
    return err.strip()


def write_csv(path: Path, columns: tuple[str, ...], values: dict[str, np.ndarray]) -> Path:
    """A CSV with ``columns`` in that order, each column's values at full precision."""
    n = len(next(iter(values.values())))
    rows = [",".join(repr(float(values[c][i])) for c in columns) for i in range(n)]
    path.write_text("\n".join([",".join(columns), *rows]) + "\n")
    return path


def sample_values(n: int = 6) -> dict[str, np.ndarray]:
    """Centres [mm], rotation vectors [rad] and increasing times [s] of a small random path."""
    rng = np.random.default_rng(34)
    values = {c: rng.uniform(-500.0, 500.0, n) for c in ("x", "y", "z")}
    values |= {c: rng.uniform(-0.5, 0.5, n) for c in ("rx", "ry", "rz")}
    values["t_s"] = 2.0 + np.cumsum(rng.uniform(0.1, 1.0, n))
    return values


# ---- item 1: columns by name, in any order


@pytest.mark.parametrize("columns", [
    ("t_s", "x", "y", "z", "rx", "ry", "rz"),  # time first, as logs are written
    ("rz", "t_s", "y", "rx", "x", "ry", "z"),
    ("z", "y", "x"),
    ("t_s", "z", "x", "y"),
    ("ry", "x", "rz", "y", "rx", "z"),
])
def test_columns_are_found_by_name_in_any_order(tmp_path, columns) -> None:
    values = sample_values()
    loaded = load_trajectory(write_csv(tmp_path / "p.csv", columns, values))
    canonical = load_trajectory(write_csv(
        tmp_path / "q.csv", tuple(c for c in COLUMNS if c in columns), values))
    expected = np.column_stack([values["x"], values["y"], values["z"]])
    np.testing.assert_array_equal(loaded.centres_mm, expected)
    np.testing.assert_array_equal(loaded.rotations, canonical.rotations)
    if "t_s" in columns:
        np.testing.assert_array_equal(loaded.times_s, values["t_s"])
    else:
        assert loaded.explicit_times_s is None
    if "rx" in columns:  # the rotation is the rotation vector's, not the identity
        angle = np.linalg.norm([values["rx"][0], values["ry"][0], values["rz"][0]])
        assert np.arccos((np.trace(loaded.rotations[0]) - 1) / 2) == pytest.approx(angle)
    else:
        np.testing.assert_array_equal(loaded.rotations, np.broadcast_to(np.eye(3), (6, 3, 3)))


@pytest.mark.parametrize("columns", [("x", "y", "z"), ("x", "y", "z", "rx", "ry", "rz"),
                                     ("x", "y", "z", "t_s"), COLUMNS])
def test_the_old_fixed_order_files_still_load(tmp_path, columns) -> None:
    values = sample_values()
    loaded = load_trajectory(write_csv(tmp_path / "old.csv", columns, values))
    np.testing.assert_array_equal(loaded.centres_mm[:, 2], values["z"])
    assert (loaded.explicit_times_s is not None) == ("t_s" in columns)


@pytest.mark.parametrize(("header", "message"), [
    ("t_s,x,z", "p.csv: the header has no column 'y'; a trajectory CSV has the columns x, y, "
     "z [mm], optionally rx, ry, rz [rad] and t_s [s], in any order, got t_s,x,z"),
    ("x,y,z,rx,rz", "p.csv: the header has no column 'ry'"),
    ("x,y,z,x", "p.csv: column 'x' appears twice in the header (columns 1 and 4), got x,y,z,x"),
    ("t_s,x,y,z,t_s", "p.csv: column 't_s' appears twice in the header (columns 1 and 5)"),
    ("time,x,y,z", "p.csv: unknown column 'time' in the header (column 1); a trajectory CSV "
     "has the columns"),
    ("x,y,z,", "p.csv: unknown column '' in the header (column 4)"),
])
def test_a_bad_header_is_one_line_naming_the_file(capsys, tmp_path, header, message) -> None:
    path = tmp_path / "p.csv"
    count = header.count(",") + 1
    path.write_text(header + "\n" + "\n".join(",".join([str(i)] * count) for i in range(4)) + "\n")
    with pytest.raises(InputFileError) as caught:
        load_trajectory(path)
    assert message in str(caught.value) and str(path) in str(caught.value)
    assert message in one_line_exit_2(capsys, ["ik", "--trajectory", str(path)])


# ---- item 2: the size, before the file is parsed


def _no_parsing(monkeypatch) -> None:
    def refuse(*_args, **_kwargs):
        raise AssertionError("the file was parsed before its size was checked")

    monkeypatch.setattr(trajectory_file, "read_csv_rows", refuse)
    monkeypatch.setattr(trajectory_file, "read_json", refuse)


def test_too_many_csv_lines_are_refused_before_parsing(tmp_path, monkeypatch) -> None:
    path = tmp_path / "long.csv"
    with path.open("w") as handle:  # the limit's points, one more and a blank line
        handle.write("x,y,z\n\n" + "".join(f"{i},0,0\n" for i in range(MAX_POINTS + 1)))
    assert path.stat().st_size < MAX_FILE_BYTES  # the line count refuses it, not the size
    _no_parsing(monkeypatch)
    start = time.perf_counter()
    with pytest.raises(InputFileError, match=f"long.csv: more than {MAX_POINTS + 1:,} lines; a "
                       f"trajectory file has at most {MAX_POINTS:,} points"):
        load_trajectory(path)
    assert time.perf_counter() - start < 2.0


def test_the_limit_itself_is_accepted(tmp_path) -> None:
    path = tmp_path / "full.csv"
    with path.open("w") as handle:
        handle.write("x,y,z\n" + "".join(f"{i},0,0\n" for i in range(MAX_POINTS)) + "\n\n")
    assert load_trajectory(path).n_points == MAX_POINTS


def test_a_file_over_the_byte_limit_is_refused_unread(tmp_path, monkeypatch) -> None:
    path = tmp_path / "huge.csv"
    with path.open("wb") as handle:  # sparse: no bytes are written
        handle.truncate(MAX_FILE_BYTES + 1)
    _no_parsing(monkeypatch)
    monkeypatch.setattr(Path, "open", lambda *_a, **_k: pytest.fail("the file was read"))
    with pytest.raises(InputFileError, match=f"huge.csv: {MAX_FILE_BYTES + 1:,} bytes; a "
                       f"trajectory file has at most {MAX_POINTS:,} points and "
                       f"{MAX_FILE_BYTES:,} bytes"):
        load_trajectory(path)


def test_a_json_file_with_too_many_lists_is_refused_before_parsing(tmp_path, monkeypatch) -> None:
    path = tmp_path / "long.json"
    points = [[i, 0, 0] for i in range(MAX_POINTS + 1)]
    path.write_text(json.dumps({"points": points, "rotvecs": [[0, 0, 0]] * (MAX_POINTS + 1)}))
    _no_parsing(monkeypatch)
    with pytest.raises(InputFileError, match=f"long.json: more than {2 * MAX_POINTS + 3:,} lists"):
        load_trajectory(path)


def test_a_json_file_within_the_lists_but_over_the_points_names_the_file(tmp_path) -> None:
    path = tmp_path / "many.json"
    path.write_text(json.dumps({"points": [[i, 0, 0] for i in range(MAX_POINTS + 1)]}))
    with pytest.raises(InvalidParameterError, match=f"many.json: {MAX_POINTS + 1:,} points; at "
                       f"most {MAX_POINTS:,} are accepted"):
        load_trajectory(path)


def test_the_command_line_refuses_a_long_file_in_one_line(capsys, tmp_path) -> None:
    path = tmp_path / "long.csv"
    path.write_text("t_s,x,y,z\n" + "".join(f"{i},{i},0,0\n" for i in range(MAX_POINTS + 1)))
    err = one_line_exit_2(capsys, ["dynamics", "--trajectory", str(path)])
    assert err == (f"dualarm-opt: error: {path}: more than {MAX_POINTS + 1:,} lines; a "
                   f"trajectory file has at most {MAX_POINTS:,} points")


# ---- item 3: durations, time steps and coordinates bounded


def test_the_duration_range_is_stated_and_its_ends_accepted() -> None:
    assert check_duration("d", MIN_TIME_STEP_S) == MIN_TIME_STEP_S
    assert check_duration("d", MAX_DURATION_S) == MAX_DURATION_S
    with pytest.raises(InvalidParameterError, match="d must be at least 1e-06 s"):
        check_duration("d", np.nextafter(MIN_TIME_STEP_S, 0.0))
    with pytest.raises(InvalidParameterError, match=r"d must be at most 1e\+08 s"):
        check_duration("d", np.nextafter(MAX_DURATION_S, np.inf))


@pytest.mark.parametrize(("duration", "message"), [
    (1e-9, "duration_s must be at least 1e-06 s (the time resolution), got 1e-09"),
    (1e-300, "duration_s must be at least 1e-06 s (the time resolution), got 1e-300"),
    (1e300, "duration_s must be at most 1e+08 s (about 3.2 years), got 1e+300"),
    (-1.0, "duration_s must be a finite number > 0, got -1.0"),
    (1e-4, "a duration of 0.0001 s is too short for the 91 points of trajectory 'z0': points "
     "44 and 45 would be 5.93e-07 s apart; time steps must be at least 1e-06 s"),
])
def test_retimed_refuses_durations_out_of_range(duration, message) -> None:
    with pytest.raises(InvalidParameterError) as caught:
        retimed(paper_trajectory("z0"), duration)
    assert message in str(caught.value)


def test_a_retiming_at_the_resolution_keeps_every_step_above_it() -> None:
    z0 = paper_trajectory("z0")
    for duration in (1e-3, 10.0, MAX_DURATION_S):
        steps = np.diff(retimed(z0, duration).times_s)
        assert steps.min() >= MIN_TIME_STEP_S
    shortest = np.diff(retimed(z0, 1.0).times_s).min()  # the steps scale with the duration
    with pytest.raises(InvalidParameterError, match="too short"):
        retimed(z0, 0.99 * MIN_TIME_STEP_S / shortest)
    assert np.diff(retimed(z0, 1.01 * MIN_TIME_STEP_S / shortest).times_s).min() >= 1e-6


def test_retimed_needs_a_trajectory() -> None:
    with pytest.raises(InvalidInputError, match="retimed needs a Trajectory, got str 'z0'; "
                       r"get_trajectory\(name\) gives a named one"):
        retimed("z0", 5.0)  # type: ignore[arg-type]
    with pytest.raises(DualArmOptError):
        retimed(None, 5.0)  # type: ignore[arg-type]


@pytest.mark.parametrize(("steps_s", "message"), [
    ([1e-300, 1.0], "p.csv, line 3: t_s (1e-300 s) is 1e-300 s after the one before; time "
     "steps must be at least 1e-06 s (the time resolution)"),
    ([1.0, 0.5 * MIN_TIME_STEP_S], "p.csv, line 4: t_s"),
    ([1e300, 1e300], "p.csv, line 4: t_s (2e+300 s) is 2e+300 s after the first; a trajectory "
     "lasts at most 1e+08 s (about 3.2 years)"),
    ([MAX_DURATION_S / 2, MAX_DURATION_S], "is 1.5e+08 s after the first"),
])
def test_times_too_close_or_too_far_apart_name_the_line(capsys, tmp_path, steps_s,
                                                        message) -> None:
    times = np.concatenate([[0.0], np.cumsum(steps_s)])
    path = tmp_path / "p.csv"
    path.write_text("t_s,x,y,z\n" + "".join(f"{float(t)!r},{3000 - 10 * i},400,0\n"
                                            for i, t in enumerate(times)))
    with pytest.raises(InvalidInputError) as caught:
        load_trajectory(path)
    assert message in str(caught.value)
    assert message in one_line_exit_2(capsys, ["dynamics", "--trajectory", str(path)])


def test_steps_at_the_resolution_and_the_longest_span_are_accepted() -> None:
    points = [[0, 0, 0], [1, 0, 0], [2, 0, 0]]
    assert from_poses(points, times_s=[5.0, 5.0 + 2e-6, 5.0 + 4e-6]).n_points == 3
    assert from_poses(points, times_s=[0.0, 1.0, MAX_DURATION_S]).times_s[-1] == MAX_DURATION_S


def test_path_speeds_that_give_steps_out_of_range_are_refused() -> None:
    z0 = paper_trajectory("z0")
    with pytest.raises(InvalidInputError, match=r"trajectory 'z0' at 1e\+300 mm/s: points 0 and "
                       r"1 are 1.75e-299 s apart; time steps must be at least 1e-06 s"):
        z0.with_speed(1e300)
    with pytest.raises(InvalidInputError, match=r"trajectory 'z0' at 1e-09 mm/s lasts 1.57e\+12 "
                       r"s; a trajectory lasts at most 1e\+08 s"):
        z0.with_speed(1e-9)
    near = [[0, 0, 0], [1e-5, 0, 0], [2e-5, 0, 0]]  # 1e-7 s apart at 100 mm/s
    with pytest.raises(InvalidInputError, match="points 0 and 1 are 1e-07 s apart"):
        from_poses(near)


@pytest.mark.parametrize(("cell", "message"), [
    ("1e400", "p.csv, line 4: y is inf; centre coordinates must be finite numbers (not NaN or "
     "infinite) [mm]"),
    ("nan", "p.csv, line 4: y is nan; centre coordinates must be finite numbers (not NaN"),
    ("-inf", "p.csv, line 4: y is -inf"),
    ("1e306", "p.csv, line 4: y is 1e+306 mm; centre coordinates lie within +-1,000,000 mm"),
    (repr(float(np.nextafter(MAX_COORDINATE_MM, np.inf))), "p.csv, line 4: y is 1e+06 mm"),
])
def test_coordinates_not_finite_or_beyond_the_bound_name_the_line(capsys, tmp_path, cell,
                                                                   message) -> None:
    rows = [["3000", "400", "0"], ["2990", "410", "0"], ["2980", cell, "0"], ["2970", "430", "0"]]
    path = tmp_path / "p.csv"
    path.write_text("x,y,z\n" + "".join(",".join(r) + "\n" for r in rows))
    with pytest.raises(InvalidInputError) as caught:
        load_trajectory(path)
    assert message in str(caught.value)
    assert message in one_line_exit_2(capsys, ["ik", "--trajectory", str(path)])


def test_the_coordinate_bound_itself_is_accepted(tmp_path) -> None:
    path = tmp_path / "far.csv"
    path.write_text(f"x,y,z\n{-MAX_COORDINATE_MM!r},0,0\n0,0,0\n{MAX_COORDINATE_MM!r},0,0\n")
    assert load_trajectory(path).centres_mm[:, 0].tolist() == [-1e6, 0.0, 1e6]


def test_rotation_vectors_are_bounded_naming_the_line(tmp_path) -> None:
    path = tmp_path / "r.csv"
    path.write_text(f"x,y,z,rx,ry,rz\n0,0,0,0,0,0\n1,0,0,0,{2 * MAX_ROTATION_VECTOR_RAD!r},0\n"
                    "2,0,0,0,0,0\n")
    with pytest.raises(InvalidInputError, match=r"r\.csv, line 3: ry is 2000 rad; "
                       "rotation-vector components lie within"):
        load_trajectory(path)


@pytest.mark.parametrize(("content", "message"), [
    ({"points": [[0, 0, 0], [1, 1e400, 0], [2, 0, 0]]}, "p.json: 'points'[1][1] is inf"),
    ({"points": [[0, 0, 0], [1, 0, 0], [2, 0, -2e6]]}, "p.json: 'points'[2][2] is -2e+06 mm"),
    ({"points": [[0, 0, 0], [1, 0, 0], [2, 0, 0]], "rotvecs": [[0, 0, 0], [0, 0, 0], [1e4, 0, 0]]},
     "p.json: 'rotvecs'[2][0] is 10000 rad"),
    ({"points": [[0, 0, 0], [1, 0, 0], [2, 0, 0]], "t_s": [0, 1e-300, 1]},
     "p.json: 't_s'[1] (1e-300 s) is 1e-300 s after the one before"),
])
def test_json_values_out_of_range_name_the_key(tmp_path, content, message) -> None:
    path = tmp_path / "p.json"
    path.write_text(json.dumps(content).replace("Infinity", "1e400"))
    with pytest.raises(InvalidInputError) as caught:
        load_trajectory(path)
    assert message in str(caught.value)


def test_the_api_names_the_point_of_a_coordinate_beyond_the_bound() -> None:
    with pytest.raises(InvalidInputError, match=r"trajectory 'far': point 1 x is 1e\+306 mm"):
        from_poses([[0, 0, 0], [1e306, 0, 0], [2, 0, 0]], name="far")
    with pytest.raises(InvalidInputError, match="trajectory 'nan': point 2 z is nan"):
        from_poses([[0, 0, 0], [1, 0, 0], [2, 0, np.nan]], name="nan")
    with pytest.raises(InvalidInputError, match="rotation vector 0 rz is inf"):
        from_poses([[0, 0, 0], [1, 0, 0], [2, 0, 0]], [[0, 0, np.inf]] + [[0, 0, 0]] * 2)


@pytest.mark.parametrize(("value", "message"), [
    ("1e-9", "argument --duration-s: the value must be at least 1e-06 s (the time resolution), "
     "got 1e-09"),
    ("1e-300", "argument --duration-s: the value must be at least 1e-06 s (the time "
     "resolution), got 1e-300"),
    ("1e300", "argument --duration-s: the value must be at most 1e+08 s (about 3.2 years), "
     "got 1e+300"),
    ("1e-4", "dualarm-opt: error: --duration-s: a duration of 0.0001 s is too short for the 91 "
     "points of trajectory 'z0': points 44 and 45 would be 5.93e-07 s apart; time steps must "
     "be at least 1e-06 s (the time resolution)"),
])
@pytest.mark.parametrize("command", ["dynamics", "ik", "select"])
def test_the_duration_option_is_bounded(capsys, command, value, message) -> None:
    assert message in one_line_exit_2(capsys, [command, "--duration-s", value])


def test_the_duration_option_states_its_range_in_its_help(capsys) -> None:
    code, out, _ = cli(capsys, ["dynamics", "--help"])
    text = " ".join(out.split())
    assert code == 0
    assert "D from 1e-06 to 1e+08 s (about 3.2 years), every time step at least 1e-06 s" in text
    assert "named in its header in any order" in text


SWEEP = ('mechanism = "paper"\ntrajectories = ["z0"]\nsolvers = ["ipopt"]\nseeds = [0]\n'
         'criteria = ["q_paper"]\n')


@pytest.mark.parametrize(("duration", "message"), [
    ("1e300", "s.toml: duration_s must be at most 1e+08 s (about 3.2 years), got 1e+300"),
    ("1e-300", "s.toml: duration_s must be at least 1e-06 s (the time resolution), got 1e-300"),
    ("1e-4", "s.toml: trajectories[0]: duration_s: a duration of 0.0001 s is too short"),
])
def test_a_sweep_s_duration_is_bounded(capsys, tmp_path, duration, message) -> None:
    spec = tmp_path / "s.toml"
    spec.write_text(f"duration_s = {duration}\n{SWEEP}")
    assert message in one_line_exit_2(capsys, ["sweep", str(spec), "--out",
                                               str(tmp_path / "out")])
    assert not (tmp_path / "out").exists()


def _panda_file(tmp_path: Path, platform: str) -> Path:
    """The dual Panda's file without its homes, with a ``[platform]`` table appended."""
    data = Path(dualarm_opt.__file__).parent / "data"
    (tmp_path / "panda_arm.urdf").write_bytes((data / "panda_arm.urdf").read_bytes())
    lines = [line for line in (data / "dual_panda.toml").read_text().splitlines()
             if not line.startswith("home = ")]
    path = tmp_path / "m.toml"
    path.write_text("\n".join(lines) + "\n" + platform)
    return path


@pytest.mark.parametrize(("xyz", "message"), [
    ("[1e306, 0, 0.4]", "m.toml: platform.home_xyz[0] is 1e+306 m; the platform's centre lies "
     "within +-1,000 m (1 km) of the origin"),
    ("[0.5, -1000.5, 0.4]", "m.toml: platform.home_xyz[1] is -1000.5 m"),
])
def test_a_platform_home_beyond_the_bound_is_one_line(capsys, tmp_path, xyz, message) -> None:
    path = _panda_file(tmp_path, f"[platform]\nhome_xyz = {xyz}\n")
    assert message in one_line_exit_2(capsys, ["home", "--mechanism", str(path)])


def test_every_order_of_the_seven_columns_loads_the_same(tmp_path) -> None:
    values = sample_values(4)
    reference = load_trajectory(write_csv(tmp_path / "ref.csv", COLUMNS, values))
    for k, columns in enumerate(itertools.islice(itertools.permutations(COLUMNS), 0, None, 97)):
        loaded = load_trajectory(write_csv(tmp_path / f"p{k}.csv", columns, values))
        np.testing.assert_array_equal(loaded.centres_mm, reference.centres_mm)
        np.testing.assert_array_equal(loaded.rotations, reference.rotations)
        np.testing.assert_array_equal(loaded.times_s, reference.times_s)


# ---- item 5: the orders of the difference rules, measured


REFINEMENTS = (40, 160, 640)  # points: each step about four times shorter than the last
SEEDS = range(5)


def uneven_times(n: int, seed: int, uneven: bool = True) -> np.ndarray:
    """``n`` times over [0, 2] s, each step drawn from [0.5, 1.5] times the mean (or equal)."""
    steps = np.random.default_rng(seed).uniform(0.5, 1.5, n - 1) if uneven else np.ones(n - 1)
    times = np.concatenate([[0.0], np.cumsum(steps)])
    return times * (2.0 / times[-1])


def rms(values: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(values))))


def observed_orders(errors: dict[int, float]) -> list[float]:
    """log(e_n / e_4n) / log(4) for each refinement: 1 for first order, 2 for second."""
    ns = sorted(errors)
    return [float(np.log(errors[a] / errors[b]) / np.log(b / a)) for a, b in itertools.pairwise(ns)]


def measured(rule, uneven: bool = True) -> dict[str, list[float]]:
    """The observed orders of each curve ``rule(times)`` gives, on q = sin 3t [rad].

    ``rule`` returns {name: (values, where [s], derivative)}; the RMS error of each,
    averaged over :data:`SEEDS` random grids, is taken at each refinement.
    """
    errors: dict[str, dict[int, float]] = {}
    exact = {1: lambda t: 3 * np.cos(3 * t), 2: lambda t: -9 * np.sin(3 * t)}
    for n in REFINEMENTS:
        runs: dict[str, list[float]] = {}
        for seed in SEEDS:
            times = uneven_times(n, seed, uneven)
            for name, (values, where, order) in rule(np.sin(3 * times)[:, None], times).items():
                runs.setdefault(name, []).append(rms(values - exact[order](where)))
        for name, values in runs.items():
            errors.setdefault(name, {})[n] = float(np.mean(values))
    return {name: observed_orders(e) for name, e in errors.items()}


def point_rule(q: np.ndarray, times: np.ndarray) -> dict:
    from dualarm_opt.physics.motion import point_rates

    rates, accelerations = point_rates(q, times)
    return {"rate": (rates[:, 0], times, 1), "acceleration": (accelerations[:, 0], times, 2)}


def dynamics_rule(q: np.ndarray, times: np.ndarray) -> dict:
    from dualarm_opt.physics.dynamics import path_rates

    rates, accelerations = path_rates(q, times)
    return {"rate": (rates[:, 0], times, 1), "acceleration": (accelerations[:, 0], times, 2),
            "end acceleration": (accelerations[[0, -1], 0], times[[0, -1]], 2)}


def motion_rule(q: np.ndarray, times: np.ndarray) -> dict:
    from dualarm_opt.physics.motion import joint_motion

    n = times.size
    path = from_poses(np.column_stack([np.arange(n, dtype=float), np.zeros((n, 2))]),
                      times_s=times)
    forward, central = joint_motion(q, path, "forward"), joint_motion(q, path, "central")
    middles = (times[:-1] + times[1:]) / 2
    return {
        "forward rate": (forward.velocity[:, 0], middles, 1),
        "forward acceleration": (forward.acceleration[:, 0], times[1:-1], 2),
        "central rate": (central.velocity[1:-1, 0], times[1:-1], 1),
        "central end rate": (central.velocity[[0, -1], 0], times[[0, -1]], 1),
        "central acceleration": (central.acceleration[2:-2, 0], times[2:-2], 2),
    }


def test_point_rates_are_second_order_on_uneven_steps() -> None:
    orders = measured(point_rule)
    assert set(orders) == {"rate", "acceleration"}
    for name, found in orders.items():
        assert min(found) > 1.8, (name, found)


def test_point_rates_are_exact_for_cubics_at_uneven_steps() -> None:
    from dualarm_opt.physics.motion import point_rates

    times = uneven_times(9, 3) * 3.0
    q = np.stack([2.0 - times + 0.5 * times**2 - 0.3 * times**3, 0.25 * times**2], axis=1)
    rates, accelerations = point_rates(q, times)
    np.testing.assert_allclose(accelerations[:, 0], 1.0 - 1.8 * times, rtol=0, atol=1e-10)
    np.testing.assert_allclose(accelerations[:, 1], 0.5, rtol=0, atol=1e-11)
    np.testing.assert_allclose(rates[:, 1], 0.5 * times, rtol=0, atol=1e-12)  # a parabola's


def test_the_documented_orders_of_today_s_rules() -> None:
    """docs/physics.md and the motion module state these orders: each is measured here.

    ``path_rates`` (the dynamics) takes :func:`point_rates`' rule: second order
    on uneven steps too.
    """
    dynamics = measured(dynamics_rule)
    assert min(dynamics["rate"]) > 1.8
    assert min(dynamics["acceleration"]) > 1.8, dynamics
    assert min(dynamics["end acceleration"]) > 1.7, dynamics
    motion = measured(motion_rule)
    for second in ("forward rate", "central rate"):
        assert min(motion[second]) > 1.8, (second, motion[second])
    for first in ("forward acceleration", "central end rate", "central acceleration"):
        assert all(0.7 < k < 1.5 for k in motion[first]), (first, motion[first])
    equal = measured(motion_rule, uneven=False)  # on equal steps the accelerations are second
    assert min(equal["forward acceleration"]) > 1.8 and min(equal["central acceleration"]) > 1.8


def test_the_central_acceleration_at_the_ends_tends_to_half_of_it_on_equal_steps() -> None:
    from dualarm_opt.physics.motion import joint_motion

    times = uneven_times(2001, 0, uneven=False)
    q = np.sin(3 * times)[:, None]
    path = from_poses(np.column_stack([np.arange(2001.0), np.zeros((2001, 2))]), times_s=times)
    last = joint_motion(q, path, "central").acceleration[-2:, 0]
    np.testing.assert_allclose(last / (-9 * np.sin(3 * times[-2:])), [0.75, 0.5], atol=0.01)


@pytest.mark.parametrize("name", ["z0", "z1000"])
def test_point_rates_on_the_paper_s_equal_steps_are_the_three_point_rules(name) -> None:
    """The uniform case is unchanged: the cubic term vanishes, the classical rules remain."""
    from dualarm_opt.physics.motion import point_rates

    times = paper_trajectory(name).times_s
    rng = np.random.default_rng(7)
    q = np.sin(times)[:, None] * rng.uniform(0.5, 2.0, 14) + rng.normal(size=(91, 14)) * 1e-3
    h = times[1] - times[0]
    classical = ((q[2:] - q[:-2]) / (2 * h), (q[2:] - 2 * q[1:-1] + q[:-2]) / h**2)
    for new, old in zip(point_rates(q, times), classical, strict=True):
        scale = np.abs(old).max(axis=0)
        inner = new[1:-1]
        assert np.all(np.abs(inner - old) <= 1e-9 * scale), np.abs(inner - old).max()


def test_on_steps_equal_to_the_last_bit_the_accelerations_are_the_three_point_rule() -> None:
    from dualarm_opt.physics.motion import point_rates

    times = np.arange(12) * 0.25  # exact binary steps
    q = np.random.default_rng(5).normal(size=(12, 3))
    _, accelerations = point_rates(q, times)
    three_point = 2 * (np.diff(q, axis=0)[1:] / 0.25 - np.diff(q, axis=0)[:-1] / 0.25) / 0.5
    np.testing.assert_array_equal(accelerations[1:-1], three_point)


def test_point_rates_refuse_what_they_cannot_difference() -> None:
    from dualarm_opt.physics.motion import point_rates

    with pytest.raises(InvalidInputError, match="at least 4 points, got 3"):
        point_rates(np.zeros((3, 2)), [0.0, 1.0, 2.0])
    with pytest.raises(InvalidInputError, match="increase strictly"):
        point_rates(np.zeros((4, 2)), [0.0, 1.0, 1.0, 2.0])
    with pytest.raises(InvalidInputError, match="shape"):
        point_rates(np.zeros((5, 2)), [0.0, 1.0, 2.0, 3.0])
