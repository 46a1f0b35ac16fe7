"""The registries: built-ins and plugins through entry points, one entry a name, unknown refused."""

from __future__ import annotations

import json
import os
import pickle
import subprocess
import sys
import threading
import time
from importlib.metadata import entry_points
from pathlib import Path

import pytest
from cli_run import cli

import dualarm_opt.plugins
from dualarm_opt.exceptions import (
    DualArmOptError,
    InvalidParameterError,
    PluginError,
    UnknownNameError,
)
from dualarm_opt.mechanism import (
    build_mechanism,
    get_mechanism,
    get_study_defaults,
    mechanism_parameters,
)
from dualarm_opt.mechanism.builtins import (
    BUILTIN_MECHANISMS,
    mechanism_names,
    register_mechanism,
)
from dualarm_opt.plugins import Registry, callable_plugin
from dualarm_opt.solvers import (
    SOLVERS,
    generic_solvers,
    is_stochastic,
    make_limb_solvers,
    register_solver,
    solvers_for,
)
from dualarm_opt.solvers.registry import SOLVER_PLUGINS
from dualarm_opt.trajectory import NAMED_TRAJECTORIES, get_trajectory, line, register_trajectory

REGISTRIES = (BUILTIN_MECHANISMS, NAMED_TRAJECTORIES, SOLVER_PLUGINS)
BUILT_INS = {
    "dualarm_opt.mechanisms": {"dual-panda", "paper", "stewart"},
    "dualarm_opt.trajectories": {"panda-arc", "stewart-lift", "z0", "z1000"},
    "dualarm_opt.solvers": {"analytic", "exact", "ipopt", "pso", "qp"},
}

#: A third-party plugin package: a mechanism, its trajectory and a generic solver.
PLUGIN_MODULE = '''
from dualarm_opt.mechanism import Mechanism, StudyDefaults, stewart_mechanism
from dualarm_opt.mechanism.builtins import BuiltinMechanism
from dualarm_opt.solvers import IpoptSolver, SolverPlugin
from dualarm_opt.trajectory import line


def _tiny(values):
    stewart = stewart_mechanism(**{"height_mm": 400.0, **values})
    return Mechanism("tiny", stewart.limbs)


TINY = BuiltinMechanism("tiny", _tiny, lambda: {"height_mm": 400.0},
                        defaults=StudyDefaults(per_limb=1, trajectory="tiny-lift"))
NOT_A_MECHANISM = 42


def tiny_lift():
    return line([0.0, 0.0, 400.0], [10.0, 0.0, 410.0], n_points=5, name="tiny-lift")


class TinySolver(IpoptSolver):
    name = "tiny-ipopt"


TINY_SOLVER = SolverPlugin(TinySolver, generic=True)
'''
TINY_ENTRY_POINTS = {
    "dualarm_opt.mechanisms": {"tiny": "tinyplugin:TINY"},
    "dualarm_opt.trajectories": {"tiny-lift": "tinyplugin:tiny_lift"},
    "dualarm_opt.solvers": {"tiny-ipopt": "tinyplugin:TINY_SOLVER"},
}


def write_distribution(root: Path, name: str, groups: dict[str, dict[str, str]],
                       module: str | None = None) -> Path:
    """The distribution ``name`` 1.0 installed in ``root``: its metadata and its module."""
    info = root / f"{name}-1.0.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {name}\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text("".join(
        f"[{group}]\n" + "".join(f"{key} = {value}\n" for key, value in points.items()) + "\n"
        for group, points in groups.items()))
    if module is not None:
        (root / f"{name}.py").write_text(module)
    return root


@pytest.fixture
def unloaded(monkeypatch: pytest.MonkeyPatch) -> None:
    """The registries as a fresh process has them, nothing loaded (restored afterwards)."""
    for registry in REGISTRIES:
        monkeypatch.setattr(registry, "_entries", {})
        monkeypatch.setattr(registry, "_origins", {})
        monkeypatch.setattr(registry, "_loaded", False)


@pytest.fixture
def installed(monkeypatch: pytest.MonkeyPatch, tmp_path: Path, unloaded: None):
    """Install a distribution in a folder on ``sys.path``, with its module, for one test."""
    modules: list[str] = []

    def install(name: str, groups: dict[str, dict[str, str]], module: str | None = None) -> Path:
        root = write_distribution(tmp_path / name, name, groups, module)
        monkeypatch.syspath_prepend(str(root))
        modules.append(name)
        return root

    yield install
    for name in modules:
        sys.modules.pop(name, None)


def test_the_built_ins_are_entry_points_of_dualarm_opt() -> None:
    for group, names in BUILT_INS.items():
        points = {ep.name: ep for ep in entry_points(group=group)}
        assert names <= set(points)
        assert {points[name].dist.name.replace("-", "_") for name in names} == {"dualarm_opt"}
    assert set(mechanism_names()) >= BUILT_INS["dualarm_opt.mechanisms"] | {"FILE.toml"}
    for name in BUILT_INS["dualarm_opt.mechanisms"]:
        assert get_mechanism(name).name == name
        assert BUILTIN_MECHANISMS.origin(name).startswith(f"entry point '{name} = dualarm_opt.")
    for name in BUILT_INS["dualarm_opt.trajectories"]:
        assert get_trajectory(name).name == name
    for name in BUILT_INS["dualarm_opt.solvers"]:
        assert SOLVERS[name] is entry_points(group="dualarm_opt.solvers")[name].load().solver
    assert generic_solvers() == ("exact", "ipopt", "pso", "qp")
    assert "analytic" in solvers_for(get_study_defaults("paper"))
    assert "analytic" not in solvers_for(get_study_defaults("stewart"))


def test_importing_the_package_registers_nothing(tmp_path: Path) -> None:
    """In a fresh process the registries stay unloaded until their first read."""
    script = """
import json, sys
import dualarm_opt, dualarm_opt.paper
from dualarm_opt.mechanism.builtins import BUILTIN_MECHANISMS
from dualarm_opt.solvers.registry import SOLVER_PLUGINS
from dualarm_opt.trajectory import NAMED_TRAJECTORIES
registries = (BUILTIN_MECHANISMS, NAMED_TRAJECTORIES, SOLVER_PLUGINS)
before = [r.loaded for r in registries] + [len(r._entries) for r in registries]
dualarm_opt.get_mechanism("stewart")
print(json.dumps([before, [r.loaded for r in registries]]))
"""
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          cwd=tmp_path, check=True)
    before, after = json.loads(done.stdout)
    assert before == [False, False, False, 0, 0, 0]
    assert after == [True, False, False]
    script = "import sys, dualarm_opt; print('dualarm_opt.paper' in sys.modules)"
    imported = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                              cwd=tmp_path, check=True)
    assert imported.stdout.strip() == "False"


def test_a_plugin_package_is_offered_by_name(installed, capsys: pytest.CaptureFixture[str]) -> None:
    installed("tinyplugin", TINY_ENTRY_POINTS, PLUGIN_MODULE)
    assert mechanism_names()[-2:] == ["tiny", "FILE.toml"]
    tiny = get_mechanism("tiny")
    assert tiny.name == "tiny"
    assert BUILTIN_MECHANISMS.origin("tiny") == (
        "entry point 'tiny = tinyplugin:TINY' of distribution 'tinyplugin 1.0'")
    assert mechanism_parameters("tiny") == {"height_mm": 400.0}
    assert build_mechanism("tiny", {"height_mm": 450.0}).name == "tiny"
    assert get_trajectory("tiny-lift").n_points == 5
    assert generic_solvers() == ("exact", "ipopt", "pso", "qp", "tiny-ipopt")
    assert solvers_for(get_study_defaults("tiny"))[-1] == "tiny-ipopt"
    assert get_study_defaults("tiny").trajectory == "tiny-lift"
    assert not is_stochastic("tiny-ipopt")
    assert make_limb_solvers("tiny-ipopt", tiny).solvers[0].name == "tiny-ipopt"
    code, out, _ = cli(capsys, ["schemes", "--help"])
    assert code == 0 and "stewart, tiny)" in " ".join(out.split())


def test_a_plugin_reaches_a_fresh_process(tmp_path: Path) -> None:
    """A worker process (a Dask worker, the command line) finds the plugin by itself."""
    root = write_distribution(tmp_path / "site", "tinyplugin", TINY_ENTRY_POINTS, PLUGIN_MODULE)
    script = ("from dualarm_opt import get_mechanism, get_trajectory, SOLVERS\n"
              "print(get_mechanism('tiny').name, get_trajectory('tiny-lift').name,"
              " SOLVERS['tiny-ipopt'].__name__)")
    env = {**os.environ, "PYTHONPATH": str(root)}
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          cwd=tmp_path, env=env, check=True)
    assert done.stdout.split() == ["tiny", "tiny-lift", "TinySolver"]


def test_a_plugin_that_fails_to_import_is_the_library_s_error(installed) -> None:
    root = installed("brokenplugin", {"dualarm_opt.mechanisms": {"broken": "no_such_mod:X"}})
    with pytest.raises(PluginError) as caught:
        get_mechanism("stewart")
    error = caught.value
    assert isinstance(error, DualArmOptError)
    assert str(error).startswith("entry point 'broken = no_such_mod:X' of distribution "
                                 "'brokenplugin 1.0' (group 'dualarm_opt.mechanisms') failed "
                                 "to load: ModuleNotFoundError")
    assert (error.group, error.name, error.distributions) == (
        "dualarm_opt.mechanisms", "broken", ("brokenplugin 1.0",))
    assert isinstance(error.__cause__, ModuleNotFoundError)
    again = pickle.loads(pickle.dumps(error))  # as a worker process sends it back
    assert (str(again), again.distributions) == (str(error), error.distributions)
    # Nothing of the group is kept: with the plugin gone, the next read loads the built-ins.
    assert not BUILTIN_MECHANISMS.loaded and BUILTIN_MECHANISMS._entries == {}
    sys.path.remove(str(root))
    assert get_mechanism("stewart").name == "stewart"


@pytest.mark.parametrize(("value", "problem"), [
    ("tinyplugin:NOT_A_MECHANISM", "it must name a BuiltinMechanism, got int 42"),
    ("tinyplugin:TINY", "its BuiltinMechanism is named 'tiny', not 'other'"),
])
def test_an_entry_point_of_the_wrong_object_is_refused(installed, value: str,
                                                       problem: str) -> None:
    installed("tinyplugin", {"dualarm_opt.mechanisms": {"other": value}}, PLUGIN_MODULE)
    with pytest.raises(PluginError, match=f"is not a mechanism plugin: {problem}") as caught:
        mechanism_names()
    assert caught.value.distributions == ("tinyplugin 1.0",)


def test_a_solver_entry_point_must_be_a_solver_plugin(installed) -> None:
    installed("tinyplugin", {"dualarm_opt.solvers": {"tiny-ipopt": "tinyplugin:TinySolver"}},
              PLUGIN_MODULE)
    with pytest.raises(PluginError, match="it must name a SolverPlugin, got the class TinySolver"):
        SOLVERS["ipopt"]


def test_one_name_from_two_distributions_is_refused(installed) -> None:
    installed("dupplugin", {"dualarm_opt.mechanisms": {"stewart": "dupplugin:X"}})
    with pytest.raises(PluginError, match="two distributions offer 'stewart'") as caught:
        get_mechanism("paper")
    message = str(caught.value)
    assert "'stewart = dualarm_opt.mechanism.builtins.stewart:STEWART_PLUGIN' of " \
           "distribution 'dualarm_opt " in message
    assert "'stewart = dupplugin:X' of distribution 'dupplugin 1.0'" in message
    assert caught.value.distributions[1] == "dupplugin 1.0"
    assert caught.value.distributions[0].startswith("dualarm_opt ")


def test_without_the_package_s_own_entry_points_nothing_is_silently_empty() -> None:
    registry = Registry("widget", callable_plugin, "dualarm_opt.no-such-group")
    with pytest.raises(PluginError, match="declares no entry point of group"):
        len(registry)
    assert not registry.loaded


def test_many_threads_load_a_registry_once(monkeypatch: pytest.MonkeyPatch,
                                           unloaded: None) -> None:
    calls = []
    real = dualarm_opt.plugins._group_entry_points

    def slow(group: str):
        calls.append(group)
        time.sleep(0.05)  # every thread arrives while the first one loads
        return real(group)

    monkeypatch.setattr(dualarm_opt.plugins, "_group_entry_points", slow)
    seen: list[list[str]] = []
    threads = [threading.Thread(target=lambda: seen.append(list(NAMED_TRAJECTORIES)))
               for _ in range(8)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert calls == ["dualarm_opt.trajectories"]
    assert seen == [["panda-arc", "stewart-lift", "z0", "z1000"]] * 8


def test_a_solver_name_registered_twice_is_refused_and_listed_once() -> None:
    before = (dict(SOLVERS), generic_solvers())
    with pytest.raises(InvalidParameterError, match="'ipopt' is registered already"):
        register_solver(SOLVERS["ipopt"], generic=True)
    assert (dict(SOLVERS), generic_solvers()) == before
    assert generic_solvers().count("ipopt") == 1


def test_a_mechanism_name_registered_twice_is_refused() -> None:
    before = dict(BUILTIN_MECHANISMS)
    with pytest.raises(InvalidParameterError, match="'stewart' is registered already"):
        register_mechanism(BUILTIN_MECHANISMS["stewart"])
    assert before == dict(BUILTIN_MECHANISMS)


def test_a_trajectory_name_registered_twice_is_refused(unloaded: None) -> None:
    def short() -> object:
        return line([0.0, 0.0, 0.0], [0.0, 0.0, 30.0], n_points=4, name="short")

    with pytest.raises(InvalidParameterError, match=r"'z0' is registered already \(entry point"):
        register_trajectory("z0", short)
    assert get_trajectory("z0").n_points == 91
    register_trajectory("short", short)
    assert get_trajectory("short").n_points == 4
    assert NAMED_TRAJECTORIES.origin("short") == "register_trajectory"
    with pytest.raises(InvalidParameterError, match="'short' is registered already"):
        register_trajectory("short", short)


@pytest.mark.parametrize(("read", "kind"), [
    (lambda: get_mechanism("nope"), "mechanism"),
    (lambda: BUILTIN_MECHANISMS["nope"], "mechanism"),
    (lambda: get_trajectory("nope"), "trajectory"),
    (lambda: SOLVERS["nope"], "solver"),
    (lambda: is_stochastic("nope"), "solver"),
])
def test_an_unknown_name_is_the_library_s_error(read, kind: str) -> None:
    with pytest.raises(UnknownNameError, match=f"unknown {kind} 'nope'; available: ") as caught:
        read()
    assert caught.value.kind == kind and caught.value.available
    assert is_stochastic("pso") and not is_stochastic("ipopt")
