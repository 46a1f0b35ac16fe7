"""Benchmark of the main job: the whole paper study with default settings.

Runs ``run_paper``, what ``dualarm-opt paper`` runs (PSO with the paper's
settings over 3 seeds, and IPOPT, on both trajectories, with all figures and
tables, then the study pipeline on the paper's spec with its pictures) ``--repeat`` times
for each number of worker processes and prints every run and the median,
then the peak memory of this process. Target (2-core machine): <= 15 s with 2 workers.

Usage: ``python benchmarks/bench_paper.py [--repeat N] [workers ...]``
(default: 3 repeats, workers 2 and 1)
"""

from __future__ import annotations

import argparse
import platform
import resource
import statistics
import tempfile
import time
from datetime import date

from figures import record

from dualarm_opt.app.paper_run import run_paper


def main() -> None:
    parser = argparse.ArgumentParser(description="Time the paper study.")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("workers", type=int, nargs="*", default=[2, 1])
    args = parser.parse_args()
    print(f"{date.today()}, {platform.machine()}, {platform.python_version()}")
    for workers in args.workers:
        times = []
        for _ in range(args.repeat):
            with tempfile.TemporaryDirectory() as out:
                start = time.perf_counter()
                run_paper(f"{out}/results", workers=workers)
                times.append(time.perf_counter() - start)
        runs = ", ".join(f"{t:.1f}" for t in times)
        record(f"dualarm-opt paper, {workers} worker(s)", statistics.median(times), "s",
               15.0 if workers == 2 else None)
        print(f"paper study, {workers} worker(s): median {statistics.median(times):.1f} s "
              f"over {len(times)} runs ({runs} s); target <= 15 s with 2 workers")
    peak_mib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"peak resident memory of the main process: {peak_mib:.0f} MiB")


if __name__ == "__main__":
    main()
