"""Explicit times and the quintic retiming (issue 22): closed form, differences, files."""

from __future__ import annotations

import json
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from dualarm_opt.exceptions import InputFileError, InvalidInputError, InvalidParameterError
from dualarm_opt.paper.trajectories import paper_trajectory
from dualarm_opt.physics.motion import joint_motion
from dualarm_opt.timing import (
    QUINTIC_PEAK_SPEED,
    quintic_inverse,
    quintic_progress,
    retimed,
)
from dualarm_opt.trajectory import from_poses, get_trajectory, line, load_trajectory

LENGTH_MM, DURATION_S = 1000.0, 10.0


def quintic_speed(t, length, duration):
    """The closed form ds/dt of the quintic law [mm/s]."""
    tau = t / duration
    return length / duration * 30 * tau**2 * (1 - tau) ** 2


def quintic_acceleration(t, length, duration):
    """The closed form d2s/dt2 of the quintic law [mm/s^2]."""
    tau = t / duration
    return length / duration**2 * 60 * tau * (1 - tau) * (1 - 2 * tau)


# ---- explicit times on a Trajectory


def test_explicit_times_are_the_times_and_allow_a_dwell() -> None:
    points = [[0, 0, 0], [10, 0, 0], [10, 0, 0], [30, 0, 0]]
    with pytest.raises(InvalidInputError, match="coincide"):
        from_poses(points)
    t = from_poses(points, times_s=[2.0, 3.0, 5.0, 5.5])
    np.testing.assert_array_equal(t.times_s, [2.0, 3.0, 5.0, 5.5])  # kept as given, from 2 s
    np.testing.assert_array_equal(t.durations_s, [1.0, 2.0, 0.5])
    t.times_s[0] = 99.0  # a copy: the trajectory keeps its times
    assert t.times_s[0] == 2.0
    motion = joint_motion(np.array([[0.0], [1.0], [1.0], [3.0]]), t)
    np.testing.assert_array_equal(motion.velocity[:, 0], [1.0, 0.0, 4.0])  # dwelling
    np.testing.assert_array_equal(motion.velocity_times_s, [2.0, 3.0, 5.0])


def test_constant_speed_timing_is_unchanged() -> None:
    z0 = paper_trajectory("z0")
    assert z0.explicit_times_s is None and get_trajectory("z0").explicit_times_s is None
    np.testing.assert_array_equal(z0.times_s,
                                  np.concatenate([[0.0], np.cumsum(z0.segment_lengths_mm / 100.0)]))
    timed = z0.with_times(z0.times_s)
    np.testing.assert_array_equal(timed.times_s, z0.times_s)
    assert timed.with_speed(100.0).explicit_times_s is None  # with_speed drops the times


@pytest.mark.parametrize(("times", "match"), [
    ([0.0, 1.0], "2 times for 3 points"),
    ([[0.0, 1.0, 2.0]], r"shape \(1, 3\) of times for 3 points"),
    ([0.0, np.nan, 2.0], "time 1 is nan; times must be finite"),
    ([0.0, 1.0, np.inf], "time 2 is inf"),
    ([-1.0, 1.0, 2.0], "time 0 is -1 s; times start at 0 or later"),
    ([0.0, 1.0, 1.0], r"time 2 \(1 s\) is not after the one before \(1 s\)"),
    ([0.0, 2.0, 1.0], "time 2 .* not after"),
    (["a", "b", "c"], "must be numbers"),
])
def test_bad_times_are_refused_naming_the_time(times, match) -> None:
    with pytest.raises(InvalidInputError, match=match):
        from_poses([[0, 0, 0], [1, 0, 0], [2, 0, 0]], times_s=times, name="p")


# ---- non-uniform forward differences


@given(st.lists(st.floats(0.01, 10.0), min_size=3, max_size=30),
       st.floats(-5.0, 5.0), st.floats(-5.0, 5.0))
def test_forward_differences_are_exact_on_a_parabola_at_any_steps(steps, c, b) -> None:
    times = np.concatenate([[0.0], np.cumsum(steps)])
    t = from_poses(np.column_stack([times, np.zeros((times.size, 2))]), times_s=times)
    q = (c * times**2 + b * times)[:, None]
    motion = joint_motion(q, t)
    scale = abs(c) * times[-1] + abs(b) + 1.0
    np.testing.assert_allclose(motion.velocity[:, 0], c * (times[:-1] + times[1:]) + b,
                               rtol=0, atol=1e-11 * scale)
    np.testing.assert_allclose(motion.acceleration[:, 0], 2 * c, rtol=0,
                               atol=1e-9 * scale * max(1.0, 1 / min(steps)) ** 2)


def test_equal_explicit_steps_give_eq_14_bit_for_bit() -> None:
    # Segments of exactly 10 mm at 10 mm/s: steps of exactly 1 s either way.
    points = np.column_stack([10.0 * np.arange(12), np.zeros((12, 2))])
    constant = from_poses(points, speed_mm_s=10.0)
    timed = from_poses(points, times_s=np.arange(12.0))
    q = np.random.default_rng(3).normal(size=(12, 5))
    for method in ("forward", "central"):
        a, b = joint_motion(q, constant, method), joint_motion(q, timed, method)
        np.testing.assert_array_equal(a.velocity, b.velocity)
        np.testing.assert_array_equal(a.acceleration, b.acceleration)


# ---- the quintic law


def test_the_quintic_law_in_closed_form() -> None:
    tau = np.linspace(0.0, 1.0, 100_001)
    s = quintic_progress(tau)
    assert s[0] == 0.0 and s[-1] == 1.0 and np.all(np.diff(s) > 0)
    h = tau[1] - tau[0]
    speed = np.gradient(s, h)  # second order, one-sided at the ends
    assert abs(speed[0]) < 1e-8 and abs(speed[-1]) < 1e-8
    start, end = (s[2] - 2 * s[1] + s[0]) / h**2, (s[-1] - 2 * s[-2] + s[-3]) / h**2
    assert abs(start) < 1e-3 and abs(end) < 1e-3  # s''(h) = O(h); the peak is 10 / sqrt(3)
    assert np.argmax(speed) == 50_000 and speed.max() == pytest.approx(QUINTIC_PEAK_SPEED, 1e-9)


def exact_progress(tau: float) -> Fraction:
    t = Fraction(tau)
    return t**3 * (10 - 15 * t + 6 * t**2)


@settings(derandomize=True)  # fixed examples: the claim is to 2 floats, not proved for all
@example(7.530549640738901e-132)  # cbrt(p / 10) rounds above the root: the bracket must not
@given(st.just(0.0) | st.floats(1e-300, 1.0))  # below, tau^3 is a subnormal float
def test_the_inverse_inverts_to_machine_precision(p) -> None:
    tau = float(quintic_inverse(p))
    assert 0.0 <= tau <= 1.0
    # The exact root lies within two floats of tau (exact rational arithmetic).
    below, above = tau, tau
    for _ in range(2):
        below, above = np.nextafter(below, -1.0), np.nextafter(above, 2.0)
    assert exact_progress(max(below, 0.0)) <= Fraction(p) <= exact_progress(min(above, 1.0))
    assert quintic_inverse(0.0) == 0.0 and quintic_inverse(1.0) == 1.0


def test_the_inverse_keeps_relative_precision_near_zero() -> None:
    p = np.array([1e-300, 1e-30, 1e-12])
    np.testing.assert_allclose(quintic_progress(quintic_inverse(p)), p, rtol=1e-15)
    with pytest.raises(InvalidInputError, match=r"\[0, 1\]"):
        quintic_inverse([0.5, 1.5])


def test_retimed_line_follows_the_closed_form() -> None:
    path = line([0, 0, 0], [LENGTH_MM, 0, 0], n_points=2001)
    t = retimed(path, DURATION_S)
    times, s = t.times_s, t.centres_mm[:, 0]
    assert times[0] == 0.0 and times[-1] == DURATION_S  # exactly
    np.testing.assert_array_equal(t.centres_mm, path.centres_mm)  # the poses stay
    np.testing.assert_allclose(LENGTH_MM * quintic_progress(times / DURATION_S), s,
                               rtol=0, atol=1e-10)
    np.testing.assert_allclose(times + times[::-1], DURATION_S, rtol=0, atol=1e-13)  # symmetric
    speed = np.diff(s) / np.diff(times)  # mean speed per segment
    peak = QUINTIC_PEAK_SPEED * LENGTH_MM / DURATION_S  # 187.5 mm/s
    assert speed[999] == pytest.approx(peak, rel=1e-6) and speed.max() <= peak
    assert speed[0] < 0.01 * peak and speed[-1] < 0.01 * peak  # at rest at both ends
    finer = retimed(line([0, 0, 0], [LENGTH_MM, 0, 0], n_points=20001), DURATION_S)
    finer_speed = np.diff(finer.centres_mm[:, 0]) / np.diff(finer.times_s)
    assert finer_speed[0] < 0.25 * speed[0]  # ~ h^(2/3): tends to 0


def test_joint_accelerations_of_a_retimed_path_match_the_closed_form() -> None:
    t = retimed(line([0, 0, 0], [LENGTH_MM, 0, 0], n_points=401), DURATION_S)
    q, times = t.centres_mm[:, :1], t.times_s  # a "joint" that is the arc length [mm]
    peak = 10 / np.sqrt(3) * LENGTH_MM / DURATION_S**2  # the quintic's largest acceleration
    forward = joint_motion(q, t).acceleration[:, 0]
    middles = (times[:-1] + times[1:]) / 2
    stamps = (middles[:-1] + middles[1:]) / 2  # where two mean speeds' difference belongs
    error = np.abs(forward - quintic_acceleration(stamps, LENGTH_MM, DURATION_S))
    # First order: the first and last samples, where the steps grow fastest, err the most.
    assert error[1:-1].max() < 0.005 * peak and error.max() < 0.05 * peak
    # Eq. (14)'s division by one step would be wrong here by far more.
    eq_14 = np.diff(np.diff(q[:, 0]) / np.diff(times)) / np.diff(times)[:-1]
    eq_14_error = np.abs(eq_14 - quintic_acceleration(stamps, LENGTH_MM, DURATION_S))
    assert eq_14_error[1:-1].max() > 10 * error[1:-1].max()
    central = joint_motion(q, t, "central")  # second order, but the first steps grow fast
    np.testing.assert_allclose(central.velocity[2:-2, 0],
                               quintic_speed(times[2:-2], LENGTH_MM, DURATION_S),
                               rtol=0, atol=1e-3 * QUINTIC_PEAK_SPEED * LENGTH_MM / DURATION_S)


def test_retimed_arc_keeps_its_poses_and_its_name() -> None:
    z0 = paper_trajectory("z0")
    t = retimed(z0, 60.0)
    assert t.name == "z0" and t.times_s[-1] == 60.0
    arc_length = np.concatenate([[0.0], np.cumsum(z0.segment_lengths_mm)])
    np.testing.assert_allclose(arc_length[-1] * quintic_progress(t.times_s / 60.0), arc_length,
                               rtol=0, atol=1e-9)
    assert retimed(t, 30.0).times_s[-1] == 30.0  # times replaced


def test_a_pure_rotation_is_timed_along_its_angle() -> None:
    angles = np.array([0.0, 0.1, 0.3, 0.6, 1.0])
    rotvecs = np.column_stack([np.zeros((5, 2)), angles])
    t = retimed(from_poses(np.zeros((5, 3)), rotvecs, times_s=np.arange(5.0)), 4.0)
    np.testing.assert_allclose(quintic_progress(t.times_s / 4.0), angles / 1.0, atol=1e-12)


@pytest.mark.parametrize(("points", "rotvecs", "match"), [
    ([[0, 0, 0], [1, 0, 0], [1, 0, 0], [2, 0, 0]], None,
     "points 1 and 2 have the same centre.*t_s column"),
    ([[0, 0, 0], [1, 0, 0], [1, 0, 0], [2, 0, 0]], [[0, 0, 0], [0, 0, 0], [0, 0, 1], [0, 0, 1]],
     "points 1 and 2 have the same centre"),
    ([[0, 0, 0]] * 4, [[0, 0, 0], [0, 0, 1], [0, 0, 1], [0, 0, 2]],
     "points 1 and 2 have the same pose"),
    ([[0, 0, 0]] * 4, None, "does not move the platform"),
])
def test_paths_the_law_cannot_time_are_refused(points, rotvecs, match) -> None:
    path = from_poses(points, rotvecs, times_s=np.arange(4.0), name="p")
    with pytest.raises(InvalidInputError, match=match):
        retimed(path, 1.0)


@pytest.mark.parametrize("duration", [0.0, -1.0, np.nan, np.inf, "1", True])
def test_bad_durations_are_refused(duration) -> None:
    with pytest.raises(InvalidParameterError, match="duration_s must be a finite number > 0"):
        retimed(paper_trajectory("z0"), duration)


# ---- files


def test_csv_and_json_files_with_times(tmp_path) -> None:
    plain = tmp_path / "plain.csv"
    plain.write_text("x,y,z\n0,0,0\n1,0,0\n2,0,0\n")
    assert load_trajectory(plain).explicit_times_s is None
    timed = tmp_path / "dwell.csv"
    timed.write_text("x,y,z,t_s\n0,0,0,0.5\n1,0,0,1.5\n1,0,0,2.5\n3,0,0,3\n")
    np.testing.assert_array_equal(load_trajectory(timed).times_s, [0.5, 1.5, 2.5, 3.0])
    rotated = tmp_path / "rotated.csv"
    rotated.write_text("x,y,z,rx,ry,rz,t_s\n0,0,0,0,0,0,0\n1,0,0,0,0,0.1,1\n2,0,0,0,0,0.2,2\n")
    t = load_trajectory(rotated)
    np.testing.assert_array_equal(t.times_s, [0.0, 1.0, 2.0])
    np.testing.assert_allclose(t.rotations[2][0, 1], -np.sin(0.2))
    as_json = tmp_path / "dwell.json"
    as_json.write_text(json.dumps({"points": [[0, 0, 0], [1, 0, 0], [1, 0, 0]],
                                   "t_s": [0, 1, 4]}))
    np.testing.assert_array_equal(get_trajectory(str(as_json)).times_s, [0.0, 1.0, 4.0])


@pytest.mark.parametrize(("name", "content", "error", "match"), [
    ("a.csv", "x,y,z,t_s\n0,0,0,0\n1,0,0,1\n2,0,0,1\n", InvalidInputError,
     r"a.csv, line 4: t_s \(1 s\) is not after the one before"),
    ("a.csv", "x,y,z,t_s\n0,0,0,0\n\n1,0,0,nan\n2,0,0,2\n", InvalidInputError,
     "a.csv, line 4: t_s is nan"),
    ("a.csv", "x,y,z,t_s\n0,0,0,-1\n1,0,0,1\n2,0,0,2\n", InvalidInputError,
     "a.csv, line 2: t_s is -1 s"),
    ("a.csv", "x,y,z,t_s\n0,0,0,0\n1,0,0,1\n2,0,0\n", InputFileError, "line 4: 3 values"),
    ("a.csv", "t_s,x,y,z,t_s\n0,0,0,0,0\n", InputFileError,  # columns in any order, once
     r"a.csv: column 't_s' appears twice in the header \(columns 1 and 5\)"),
    ("a.csv", "x,y,z,t\n0,0,0,0\n", InputFileError, "header"),
    ("a.json", '{"points": [[0, 0, 0], [1, 0, 0], [2, 0, 0]], "t_s": [0, 1]}', InvalidInputError,
     "'t_s' in .*a.json: 2 times for 3 points"),
    ("a.json", '{"points": [[0, 0, 0], [1, 0, 0], [2, 0, 0]], "t_s": [0, 3, 2]}',
     InvalidInputError, r"a.json: 't_s'\[2\] \(2 s\) is not after"),
    ("a.json", '{"points": [[0, 0, 0], [1, 0, 0], [2, 0, 0]], "t_s": [0, NaN, 2]}',
     InvalidInputError, r"a.json: 't_s'\[1\] is nan"),
    ("a.json", '{"points": [[0, 0, 0], [1, 0, 0], [2, 0, 0]], "t_s": ["0", 1, 2]}',
     InputFileError, "'t_s' in .*must hold numbers"),
    ("a.json", '{"points": [[0, 0, 0], [1, 0, 0], [2, 0, 0]], "t_s": 5}',
     InputFileError, "'t_s' in .*must be a list of numbers"),
])
def test_bad_times_in_files_name_the_file_and_the_line_or_key(tmp_path, name, content, error,
                                                               match) -> None:
    path = tmp_path / name
    path.write_text(content)
    with pytest.raises(error, match=match):
        load_trajectory(path)
