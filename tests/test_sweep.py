"""Design sweeps on Dask: equal to direct studies, on a local and a separate cluster,
through a lost worker, resumable, and bad specs refused before any task runs."""

from __future__ import annotations

import csv
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

from dualarm_opt.cli import main
from dualarm_opt.mechanism import build_mechanism
from dualarm_opt.paper.robot import PAPER_DEFAULTS
from dualarm_opt.paper.trajectories import paper_trajectory
from dualarm_opt.physics.dynamics import Motors
from dualarm_opt.physics.statics import Payload
from dualarm_opt.selection import select_scheme
from dualarm_opt.sweep import load_sweep_spec, run_sweep
from dualarm_opt.sweep.task import run_task

SPEC = """\
mechanism = "paper"
trajectories = ["z0"]
solvers = ["ipopt"]
seeds = [0]
criteria = ["q_paper", "peak_torque"]
payload_kg = 20.0

[axes]
l3_mm = [200.0, 300.0]
l2_mm = { start = 150.0, stop = 200.0, num = 2 }
"""
CRITERIA = ("q_paper", "peak_torque")


@pytest.fixture(scope="module")
def spec_file(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("spec") / "design.toml"
    path.write_text(SPEC)
    return path


@pytest.fixture(scope="module")
def direct() -> dict[tuple[float, float], dict[str, tuple[str, float]]]:
    """Each design's best scheme and value per criterion, from select_scheme in this process."""
    out = {}
    for l3 in (200.0, 300.0):
        for l2 in (150.0, 200.0):
            mechanism = build_mechanism("paper", {"l3_mm": l3, "l2_mm": l2})
            result = select_scheme(mechanism, paper_trajectory("z0"), solvers=("ipopt",),
                                   criteria=CRITERIA, payload=Payload(mass_kg=20.0),
                                   study_defaults=PAPER_DEFAULTS)
            multi = result.selections["ipopt"].criteria
            out[(l3, l2)] = {name: ("|".join(" ".join(map(str, s.joints))
                                             for s in multi.candidates if s in multi.best(name)),
                                    min(multi.value(s, name) for s in multi.best(name)))
                             for name in CRITERIA}
    return out


def _by_design(summary) -> dict[tuple[float, float], dict[str, tuple[str, float]]]:
    out: dict[tuple[float, float], dict[str, tuple[str, float]]] = {}
    for row in summary:
        assert row["status"] == "ok", row["error"]
        out.setdefault((row["l3_mm"], row["l2_mm"]), {})[row["criterion"]] = (
            row["best_joints"], row["best_value"])
    return out


def _stable(summary):
    return [{k: v for k, v in row.items() if k != "time_s"} for row in summary]


@pytest.fixture(scope="module")
def local_sweep(spec_file, tmp_path_factory):
    out = tmp_path_factory.mktemp("local") / "sweep"
    return run_sweep(spec_file, out, workers=2)


def test_local_cluster_sweep_equals_the_direct_studies(local_sweep, direct) -> None:
    assert local_sweep.n_tasks == 4 and local_sweep.n_failed == 0 and local_sweep.n_run == 4
    assert _by_design(local_sweep.summary) == direct
    out = local_sweep.out_dir
    with open(out / "summary.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 8  # 4 tasks x 2 criteria
    for column in ("l3_mm", "l2_mm", "trajectory", "solver", "seed", "criterion", "best_joints",
                   "best_value", "status", "error"):
        assert column in rows[0]
    assert {row["status"] for row in rows} == {"ok"}
    table = pq.read_table(out / "results.parquet")
    assert table.num_rows == 4 * 26  # one row per task and candidate
    assert set(table.column("l3_mm").to_pylist()) == {200.0, 300.0}
    ranks = np.array(table.column("rank_peak_torque").to_pylist()).reshape(4, 26)
    assert np.all(ranks.min(axis=1) == 1)
    assert sorted(p.name for p in out.glob("map_*.png")) == [
        "map_l3_mm_l2_mm_peak_torque_z0_ipopt.png", "map_l3_mm_l2_mm_q_paper_z0_ipopt.png"]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture(scope="module")
def cluster():
    """A real Dask cluster on 127.0.0.1: a scheduler and two workers, as separate processes."""
    from distributed import Client

    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    dask = [sys.executable, "-m", "distributed.cli.dask_scheduler"]
    processes = [subprocess.Popen([*dask, "--host", "127.0.0.1", "--port", str(port),
                                   "--no-dashboard"], stderr=subprocess.DEVNULL)]
    worker = [sys.executable, "-m", "distributed.cli.dask_worker", address, "--nthreads", "1",
              "--no-dashboard"]
    processes += [subprocess.Popen(worker, stderr=subprocess.DEVNULL) for _ in range(2)]
    try:
        deadline = time.monotonic() + 60
        while True:
            try:
                with Client(address, timeout=5) as client:
                    client.wait_for_workers(2, timeout=60)
                break
            except OSError:
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.5)
        yield address
    finally:  # the workers first: with their scheduler gone they wait 8 s to reconnect
        for group in (processes[1:], processes[:1]):
            for p in group:
                p.terminate()
            for p in group:
                p.wait(timeout=30)


def test_sweep_on_a_separate_cluster_is_identical_and_leaves_it_running(
        cluster, spec_file, local_sweep, tmp_path) -> None:
    from distributed import Client

    result = run_sweep(spec_file, tmp_path / "sweep", scheduler=cluster)
    assert _stable(result.summary) == _stable(local_sweep.summary)
    with Client(cluster, timeout=5) as client:  # still there, with its two workers
        assert len(client.scheduler_info()["workers"]) == 2


def test_a_killed_worker_loses_no_task(cluster, spec_file, local_sweep, tmp_path) -> None:
    from distributed import Client

    with Client(cluster, timeout=5) as client:
        client.wait_for_workers(2, timeout=60)
        pids = list(client.run(os.getpid).values())
    killed = []

    def kill_one(result) -> None:
        if not killed:  # after the first result, while the other tasks run
            os.kill(pids[0], signal.SIGKILL)
            killed.append(pids[0])

    result = run_sweep(spec_file, tmp_path / "sweep", scheduler=cluster, progress=kill_one)
    assert killed and result.n_failed == 0 and result.n_tasks == 4
    assert _stable(result.summary) == _stable(local_sweep.summary)


def test_an_interrupted_sweep_resumes_with_only_the_missing_tasks(
        spec_file, local_sweep, tmp_path) -> None:
    from distributed import Client, LocalCluster

    out = tmp_path / "sweep"
    arrived = []

    def interrupt(result) -> None:
        arrived.append(result.task.key)
        if len(arrived) == 2:
            raise KeyboardInterrupt

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                      dashboard_address=":0") as lc, Client(lc) as client:
        with pytest.raises(KeyboardInterrupt):
            run_sweep(spec_file, out, client, progress=interrupt)
        assert {p.stem for p in (out / "tasks").glob("*.parquet")} == set(arrived)
        ran = []
        resumed = run_sweep(spec_file, out, client, resume=True,
                            progress=lambda r: ran.append(r.task.key))
    assert resumed.n_run == 2 and resumed.n_skipped == 2 and not set(ran) & set(arrived)
    assert _stable(resumed.summary) == _stable(local_sweep.summary)
    first = pq.read_table(local_sweep.out_dir / "results.parquet").drop_columns(["time_s"])
    again = pq.read_table(out / "results.parquet").drop_columns(["time_s"])
    assert first.equals(again)


@pytest.mark.parametrize(("text", "message"), [
    ("colour = 1\n" + SPEC, "unknown key 'colour'"),
    (SPEC.replace("l3_mm = [200.0, 300.0]", "l3_mm = []"), "axes.l3_mm"),
    (SPEC.replace("l3_mm =", "l9_mm ="), "unknown parameter of mechanism 'paper' 'l9_mm'"),
    (SPEC.replace('criteria = ["q_paper", "peak_torque"]', 'criteria = ["cost"]'),
     "unknown criterion 'cost'"),
    (SPEC.replace("payload_kg = 20.0\n", ""), "'peak_torque' needs a payload"),
    (SPEC.replace('trajectories = ["z0"]', 'trajectories = ["z5"]'), "unknown trajectory"),
    (SPEC.replace("num = 2", "num = 0"), "num must be an integer from 1 to 10,000"),
    ('duration_s = "long"\n' + SPEC, "duration_s must be a finite number > 0, got 'long'"),
    ("duration_s = -2.0\n" + SPEC, "duration_s must be a finite number > 0, got -2.0"),
    ("motor_mass_kg = -1.0\n" + SPEC, "motor mass_kg must be a finite number >= 0"),
    ("rotor_inertia_kg_m2 = nan\n" + SPEC, "rotor_inertia_kg_m2 must be a finite number"),
    ("payload_inertia_kg_m2 = [1, 2]\n" + SPEC, "payload_inertia_kg_m2 needs [IXX, IYY, IZZ]"),
    ("payload_inertia_kg_m2 = [1, 1, 5]\n" + SPEC, "triangle inequality"),
    ("payload_inertia_kg_m2 = [1, 1, 1]\n" + SPEC.replace("payload_kg = 20.0\n", "").replace(
        '"q_paper", "peak_torque"', '"q_paper"'), "payload_inertia_kg_m2 needs payload_kg"),
])
def test_bad_specs_are_one_line_before_any_task(capsys, tmp_path, text, message) -> None:
    spec = tmp_path / "bad.toml"
    spec.write_text(text)
    code = main(["sweep", str(spec), "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "out").exists()


def test_unreachable_scheduler_is_one_line(capsys, spec_file, tmp_path, monkeypatch) -> None:
    import dualarm_opt.cluster

    monkeypatch.setattr(dualarm_opt.cluster, "CONNECT_TIMEOUT_S", 0.5)  # 5 s: the same end
    code = main(["sweep", str(spec_file), "--out", str(tmp_path / "out"), "--scheduler",
                 f"tcp://127.0.0.1:{_free_port()}"])
    err = capsys.readouterr().err
    assert code == 2 and "cannot reach the Dask scheduler" in err
    assert len(err.strip().splitlines()) == 1 and not (tmp_path / "out").exists()


def test_tasks_have_stable_keys(spec_file) -> None:
    keys = [t.key for t in load_sweep_spec(spec_file).tasks()]
    assert keys == [t.key for t in load_sweep_spec(spec_file).tasks()] and len(set(keys)) == 4
    changed = load_sweep_spec(spec_file).tasks()
    other = spec_file.parent / "other.toml"
    other.write_text(SPEC.replace("payload_kg = 20.0", "payload_kg = 21.0"))
    assert not {t.key for t in load_sweep_spec(other).tasks()} & {t.key for t in changed}


#: The task keys of SPEC's first two designs before the payload had an inertia (issue 22).
PAYLOAD_KEYS = ["643830f614aa18f2405d", "505e9532776e118aaf59"]


def test_motors_and_a_payload_inertia_enter_the_tasks_and_their_keys(tmp_path) -> None:
    def tasks(text):
        path = tmp_path / "spec.toml"
        path.write_text(text)
        return load_sweep_spec(path).tasks()

    base = SPEC.replace("l2_mm = { start = 150.0, stop = 200.0, num = 2 }\n", "")
    plain = tasks(base)
    assert [t.key for t in plain] == PAYLOAD_KEYS and all(t.motors is None for t in plain)
    dynamic = tasks("motor_mass_kg = 3.0\nrotor_inertia_kg_m2 = 0.01\n"
                    "payload_inertia_kg_m2 = [1, 2, 2.5]\n"
                    + base.replace('"q_paper", "peak_torque"', '"dyn_rms_torque", "q_paper"'))
    assert all(t.motors == Motors(3.0, 0.01) for t in dynamic)
    assert all(t.payload.inertia_kg_m2 == ((1.0, 0.0, 0.0), (0.0, 2.0, 0.0), (0.0, 0.0, 2.5))
               for t in dynamic)
    assert not {t.key for t in dynamic} & set(PAYLOAD_KEYS)
    result = run_task(dynamic[0])
    assert result.status == "ok", result.error
    assert all(np.isfinite(row["dyn_rms_torque"]) and row["dyn_rms_torque"] > 0
               for row in result.rows)


#: Two trajectories at the constant speed, and their task keys before explicit times existed.
UNTIMED = """\
mechanism = "paper"
trajectories = ["z0", { builder = "line", name = "up", start_mm = [3000, 400, 0], \
end_mm = [3000, 400, 100], n_points = 11 }]
solvers = ["ipopt"]
seeds = [0]
criteria = ["q_paper"]
"""
UNTIMED_KEYS = ["22f4f92979d9c7b02f09", "d28bb16bd91e5caf58f1"]


def test_a_duration_retimes_every_trajectory_and_enters_the_keys(tmp_path) -> None:
    def tasks(text):
        path = tmp_path / "spec.toml"
        path.write_text(text)
        return load_sweep_spec(path).tasks()

    untimed = tasks(UNTIMED)
    assert [t.key for t in untimed] == UNTIMED_KEYS  # constant speed: keys as before
    assert all(t.trajectory.explicit_times_s is None for t in untimed)
    keys = {None: {t.key for t in untimed}}
    for duration in (60.0, 30.0):
        timed = tasks(f"duration_s = {duration}\n{UNTIMED}")
        assert [t.trajectory.times_s[-1] for t in timed] == [duration, duration]
        np.testing.assert_array_equal(timed[0].trajectory.centres_mm,
                                      untimed[0].trajectory.centres_mm)
        keys[duration] = {t.key for t in timed}
    assert len(set.union(*keys.values())) == 6  # no two timings share a key


def test_a_failing_task_is_recorded_and_the_sweep_goes_on(cluster, tmp_path) -> None:
    spec = tmp_path / "reach.toml"
    spec.write_text(SPEC.replace("[axes]\nl3_mm = [200.0, 300.0]\n"
                                 "l2_mm = { start = 150.0, stop = 200.0, num = 2 }",
                                 "[axes]\nl1_mm = [1200.0, 300.0]"))  # 3 x 300 + 200 mm < reach
    result = run_sweep(spec, tmp_path / "sweep", scheduler=cluster)
    status = {row["l1_mm"]: (row["status"], row["error"]) for row in result.summary}
    assert result.n_failed == 1 and status[1200.0] == ("ok", "")
    assert status[300.0][0] == "failed" and "IKFailedError" in status[300.0][1]
    table = pq.read_table(tmp_path / "sweep" / "results.parquet")
    assert table.num_rows == 26 + 1  # the failed task: one row without a candidate


def _copy_of(sweep, tmp_path) -> Path:
    out = tmp_path / "copy"
    shutil.copytree(sweep.out_dir, out)
    return out


def test_resume_reruns_damaged_task_files_and_rebuilds_a_damaged_summary(
        capsys, cluster, spec_file, local_sweep, tmp_path) -> None:
    out = _copy_of(local_sweep, tmp_path)
    parts = sorted((out / "tasks").glob("*.parquet"))
    parts[0].write_bytes(parts[0].read_bytes()[:100])  # truncated
    parts[1].write_bytes(b"")  # emptied
    (out / "summary.csv").write_bytes(b"\xff\xfe not UTF-8 \x80\n")
    code = main(["sweep", str(spec_file), "--out", str(out), "--resume", "--scheduler",
                 cluster])
    captured = capsys.readouterr()
    assert code == 0, captured.err
    warned = captured.err.strip().splitlines()
    assert len(warned) == 2 and all("is damaged" in w and "runs again" in w for w in warned)
    assert {parts[0].name, parts[1].name} == {Path(w.split()[2]).name for w in warned}
    assert "2 run now, 2 found done" in captured.out
    with open(out / "summary.csv", newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    with open(local_sweep.out_dir / "summary.csv", newline="", encoding="utf-8") as f:
        assert _stable(rows) == _stable(list(csv.DictReader(f)))


def test_resume_with_another_spec_is_refused_and_changes_nothing(
        capsys, spec_file, local_sweep, tmp_path) -> None:
    out = _copy_of(local_sweep, tmp_path)
    before = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}
    other = tmp_path / "other.toml"
    other.write_text(SPEC.replace("payload_kg = 20.0", "payload_kg = 21.0"))
    code = main(["sweep", str(other), "--out", str(out), "--resume"])
    err = capsys.readouterr().err
    assert code == 2 and "holds another sweep" in err and len(err.strip().splitlines()) == 1
    assert {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()} == before


def test_sweep_files_have_the_mode_the_umask_gives(local_sweep) -> None:
    umask = os.umask(0)
    os.umask(umask)
    files = [p for p in local_sweep.out_dir.rglob("*") if p.is_file()]
    assert len(files) > 6
    assert {oct(p.stat().st_mode & 0o777) for p in files} == {oct(0o666 & ~umask)}


#: 20 tasks: after the first is stored, the others keep the 2 workers busy long enough for
#: the stop signal to arrive mid-sweep (tasks take 0.05-0.9 s each; with 8 the margin fell
#: to a few tenths of a second), and the resume runs only those missing.
LONG_TASKS = 20
LONG_SPEC = SPEC.replace("l3_mm = [200.0, 300.0]", "l3_mm = { start = 200.0, stop = 300.0, "
                                                   f"num = {LONG_TASKS // 2} }}")


def _started_sweep(tmp_path) -> tuple[subprocess.Popen, Path]:
    """A 20-task sweep on 2 local workers in a process group of its own, once a task is stored."""
    spec = tmp_path / "long.toml"
    spec.write_text(LONG_SPEC)
    out = tmp_path / "sweep"
    process = subprocess.Popen(
        [sys.executable, "-m", "dualarm_opt.cli", "sweep", str(spec), "--out", str(out),
         "--workers", "2"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
        start_new_session=True)
    deadline = time.monotonic() + 120
    while not list((out / "tasks").glob("*.parquet")):
        assert process.poll() is None and time.monotonic() < deadline
        time.sleep(0.1)
    return process, out


@pytest.mark.parametrize(("group", "sig", "code", "line"), [
    (True, signal.SIGINT, 130, "dualarm-opt: interrupted"),
    (False, signal.SIGTERM, 143, "dualarm-opt: terminated"),
])
def test_a_stopped_sweep_says_one_line_and_resumes(tmp_path, group, sig, code, line) -> None:
    process, out = _started_sweep(tmp_path)
    (os.killpg if group else os.kill)(process.pid, sig)  # Ctrl-C reaches the whole group
    _, err = process.communicate(timeout=30)
    assert process.returncode == code
    assert err.decode().strip().splitlines() == [line]
    stored = {p.stem for p in (out / "tasks").glob("*.parquet")}
    resumed = run_sweep(tmp_path / "long.toml", out, workers=2, resume=True)
    assert 0 < len(stored) < LONG_TASKS  # stopped mid-sweep
    assert resumed.n_run == LONG_TASKS - len(stored) and resumed.n_failed == 0


@pytest.mark.parametrize("damage", ["task-folder", "fingerprint-garbled", "fingerprint-gone"])
def test_resume_names_what_is_wrong_with_the_folder(capsys, spec_file, local_sweep, tmp_path,
                                                    damage) -> None:
    out = _copy_of(local_sweep, tmp_path)
    if damage == "task-folder":
        part = sorted((out / "tasks").glob("*.parquet"))[0]
        part.unlink()
        part.mkdir()
        words = "is not a file; remove it"
    elif damage == "fingerprint-garbled":
        (out / "sweep.json").write_bytes(b"\x00\xff[1, 2")
        words = "sweep.json is missing or damaged"
    else:
        (out / "sweep.json").unlink()
        words = "sweep.json is missing or damaged"
    code = main(["sweep", str(spec_file), "--out", str(out), "--resume"])
    err = capsys.readouterr().err
    assert code == 2 and words in err and len(err.strip().splitlines()) == 1


def test_a_spec_whose_mechanism_does_not_close_is_refused_before_any_task(
        capsys, tmp_path) -> None:
    import dualarm_opt

    data = Path(dualarm_opt.__file__).parent / "data"
    text = (data / "dual_panda.toml").read_text().replace('"panda_arm.urdf"',
                                                          f'"{data / "panda_arm.urdf"}"')
    (tmp_path / "open.toml").write_text(text.replace("home = [0.8769", "home = [0.9769"))
    spec = tmp_path / "s.toml"
    spec.write_text('mechanism = "open.toml"\ntrajectories = ["panda-arc"]\nsolvers = ["ipopt"]\n'
                    'seeds = [0]\ncriteria = ["q_paper"]\n')
    code = main(["sweep", str(spec), "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert code == 2 and "home configuration does not close the chain" in err
    assert len(err.strip().splitlines()) == 1 and not (tmp_path / "o").exists()
