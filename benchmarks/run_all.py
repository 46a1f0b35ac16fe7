"""Run every benchmark and print one table: figure, median, target, pass or fail.

Each benchmark script runs in its own process (its output is shown as it
goes); the headline figures they record (:mod:`figures`) are gathered into a
table a reader can set beside the documentation's. The whole run takes about
ten minutes on the project's 2-core machine.

Usage: ``python benchmarks/run_all.py [bench_name ...]`` (default: all of them)
"""

from __future__ import annotations

import json
import os
import platform
import subprocess
import sys
import tempfile
from datetime import date
from pathlib import Path

from figures import FIGURES_FILE

HERE = Path(__file__).parent
BENCHMARKS = ("bench_import", "bench_cli", "bench_schemes", "bench_mechanisms", "bench_statics",
              "bench_dynamics", "bench_ik", "bench_ik_random", "bench_ik_peers", "bench_sweep",
              "bench_selection_scale", "bench_matroid", "bench_design",
              "bench_paper")


def verdict(row: dict[str, object]) -> str:
    """``pass``, ``fail``, or ``-`` without a target."""
    target, value = row["target"], row["value"]
    if target is None:
        return "-"
    assert isinstance(target, float | int) and isinstance(value, float | int)
    ok = value >= target if row["larger_is_better"] else value <= target
    return "pass" if ok else "fail"


def main() -> None:
    chosen = sys.argv[1:] or list(BENCHMARKS)
    with tempfile.TemporaryDirectory() as folder:
        sink = Path(folder) / "figures.jsonl"
        sink.touch()
        env = {**os.environ, FIGURES_FILE: str(sink)}
        for name in chosen:
            print(f"== {name}", flush=True)
            subprocess.run([sys.executable, str(HERE / f"{name}.py")], env=env, check=True)
        rows = [json.loads(line) for line in sink.read_text().splitlines()]
    print(f"\n{date.today()}, {platform.machine()}, Python {platform.python_version()}, "
          f"{os.cpu_count()} cores")
    width = max((len(r["name"]) for r in rows), default=10)
    print(f"{'figure':<{width}}  {'median':>12}  {'target':>14}  verdict")
    for row in rows:
        sign = ">=" if row["larger_is_better"] else "<="
        target = "" if row["target"] is None else f"{sign} {row['target']:g} {row['unit']}"
        print(f"{row['name']:<{width}}  {row['value']:>8.4g} {row['unit']:<3}  {target:>14}  "
              f"{verdict(row)}")


if __name__ == "__main__":
    main()
