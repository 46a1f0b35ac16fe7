"""Benchmark of ``python -c "import dualarm_opt"``: wall time of a fresh interpreter.

Prints the median over ``--repeat`` runs of a new Python process that imports
the package, minus nothing (interpreter start-up included, as a user sees
it), and the interpreter alone for comparison. Target (2-core machine):
<= 0.4 s.

Usage: ``python benchmarks/bench_import.py [--repeat N]``
"""

from __future__ import annotations

import argparse
import platform
import statistics
import subprocess
import sys
import time
from datetime import date

from figures import record


def wall_s(code: str) -> float:
    """Wall time of ``python -c code`` [s]."""
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", code], check=True)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description="Time importing dualarm_opt.")
    parser.add_argument("--repeat", type=int, default=11)
    args = parser.parse_args()
    print(f"{date.today()}, {platform.machine()}, {platform.python_version()}")
    wall_s("import dualarm_opt")  # warm the file cache
    package = statistics.median(wall_s("import dualarm_opt") for _ in range(args.repeat))
    bare = statistics.median(wall_s("pass") for _ in range(args.repeat))
    record("import dualarm_opt", package, "s", 0.4)
    print(f"python -c 'import dualarm_opt': median {package:.3f} s over {args.repeat} runs "
          f"(target <= 0.4 s); the interpreter alone {bare:.3f} s")


if __name__ == "__main__":
    main()
