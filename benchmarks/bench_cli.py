"""Benchmark of the README's commands as a user runs them: whole processes, first and second run.

Each command of the README's "Use" block runs as its own process, three ways,
interleaved so that the machine's load falls on all three alike:

- ``first``: with the C compiler and an empty compiled-code cache (a new
  machine's first command: the builds start in the background);
- ``second``: with the compiler and the cache the first run filled (its
  background builds waited for, as a user's next command a few seconds later);
- ``interpreted``: with ``CC`` pointed at nothing, CasADi's interpreter only.

It prints each command's medians and the ratios compiled / interpreted.
Targets (2-core machine): no second-run ratio above 1.0, no first-run ratio
above 1.2, and ``dualarm-opt paper`` on a second run at most 15 s.

Usage: ``python benchmarks/bench_cli.py [--repeat N] [--only NAME ...] [--skip-long]``
(``--skip-long`` leaves out ``sweep`` and ``design``, which take minutes).
"""

from __future__ import annotations

import argparse
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from datetime import date
from pathlib import Path

from figures import record

#: The README's "Use" block, by a short name, with the files each writes.
COMMANDS: dict[str, list[str]] = {
    "schemes": ["schemes"],
    "schemes --json": ["schemes", "--json"],
    "schemes dual-panda": ["schemes", "--mechanism", "dual-panda"],
    "examples": ["examples", "ex", "--force"],
    "schemes file --top 10": ["schemes", "--mechanism", "examples/dual_panda.toml", "--top",
                              "10"],
    "ik": ["ik", "--trajectory", "z0", "--solver", "exact", "--out", "q.csv", "--force"],
    "select z1000 pso,ipopt": ["select", "--trajectory", "z1000", "--solvers", "pso,ipopt",
                               "--seeds", "3"],
    "solve-rate": ["solve-rate", "--mechanism", "dual-panda", "--n", "1000"],
    "select physics": ["select", "--solvers", "exact", "--criteria",
                       "q_paper,peak_torque,singularity_margin", "--payload-kg", "50"],
    "statics": ["statics", "--payload-kg", "50", "--json"],
    "dynamics": ["dynamics", "--payload-kg", "50", "--motor-mass-kg", "3", "--duration-s",
                 "20"],
    "sweep": ["sweep", "examples/sweep_paper.toml", "--out", "sweep"],
    "design": ["design", "examples/design_paper.toml", "--out", "best", "--grid", "5"],
    "paper": ["paper", "--out", "paper-results"],
    "study panda-ur5": ["study", "examples/study_panda_ur5.toml", "--out", "study"],
}
#: The commands that take minutes.
LONG = ("sweep", "design")
VARIANTS = ("first", "second", "interpreted")


def _wait_for_builds(cache: Path, timeout_s: float = 300.0) -> None:
    """Wait until no background build holds a lock in ``cache``."""
    deadline = time.monotonic() + timeout_s
    while any(cache.glob("*.lock")) and time.monotonic() < deadline:
        time.sleep(0.1)


def _run(command: list[str], folder: Path, cache: Path, variant: str) -> float:
    """One whole process of ``command`` [s]."""
    env = dict(os.environ, MPLBACKEND="Agg", DUALARM_OPT_CACHE_DIR=str(cache))
    env.pop("DUALARM_OPT_COMPILE", None)  # the default: builds in the background
    if variant == "interpreted":
        env["CC"] = "/nonexistent/cc"
    for output in ("sweep", "best", "paper-results", "study"):
        shutil.rmtree(folder / output, ignore_errors=True)
    script = Path(sys.executable).with_name("dualarm-opt")
    start = time.perf_counter()
    subprocess.run([str(script), *command], cwd=folder, env=env, check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def _measure(name: str, folder: Path, repeat: int) -> dict[str, float]:
    """The medians of the three variants of one command, interleaved."""
    times: dict[str, list[float]] = {v: [] for v in VARIANTS}
    for index in range(repeat):
        cache = folder / f"cache-{name.replace(' ', '_')}-{index}"
        shutil.rmtree(cache, ignore_errors=True)
        times["first"].append(_run(COMMANDS[name], folder, cache, "first"))
        times["interpreted"].append(_run(COMMANDS[name], folder, cache, "interpreted"))
        _wait_for_builds(cache)
        times["second"].append(_run(COMMANDS[name], folder, cache, "second"))
    return {v: statistics.median(t) for v, t in times.items()}


def _cpu() -> str:
    """The CPU's model name (Linux), or the machine type."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.partition(":")[2].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def main() -> None:
    parser = argparse.ArgumentParser(description="Time the README's commands as processes.")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--only", nargs="*", choices=list(COMMANDS))
    parser.add_argument("--skip-long", action="store_true")
    args = parser.parse_args()
    names = args.only or [n for n in COMMANDS if not (args.skip_long and n in LONG)]
    print(f"{date.today()}, {platform.machine()}, {_cpu()}, "
          f"Python {platform.python_version()}, {os.cpu_count()} cores; medians of "
          f"{args.repeat}, whole processes")
    print(f"{'command':<24} {'first':>8} {'second':>8} {'interp.':>8} "
          f"{'first/int':>9} {'second/int':>10}")
    with tempfile.TemporaryDirectory(prefix="bench-cli-") as folder:
        work = Path(folder)
        _run(COMMANDS["examples"], work, work / "cache-setup", "interpreted")
        shutil.copytree(work / "ex", work / "examples")
        for name in names:
            m = _measure(name, work, args.repeat)
            first, second = m["first"] / m["interpreted"], m["second"] / m["interpreted"]
            print(f"{name:<24} {m['first']:>7.2f}s {m['second']:>7.2f}s "
                  f"{m['interpreted']:>7.2f}s {first:>9.2f} {second:>10.2f}")
            record(f"{name}: compiled / interpreted, first run", first, "", 1.2)
            record(f"{name}: compiled / interpreted, second run", second, "", 1.0)
            if name == "paper":
                record("dualarm-opt paper from the command line, second run", m["second"],
                       "s", 15.0)
    print("targets: first/int <= 1.2, second/int <= 1.0; paper second run <= 15 s")


if __name__ == "__main__":
    main()
