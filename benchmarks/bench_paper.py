"""Benchmark of the main job: the whole paper study with default settings.

Prints the wall-clock time of ``run_paper_study`` (PSO with the paper's
settings over 3 seeds, and IPOPT, on both trajectories, with all figures and
tables) for 1 and 2 worker processes, and the peak memory of this process.
Target (2-core machine): <= 60 s with the default settings.

Usage: ``python benchmarks/bench_paper.py [workers ...]`` (default: 2 1)
"""

from __future__ import annotations

import resource
import sys
import tempfile
import time

from dualarm_opt.study import run_paper_study


def main() -> None:
    for workers in [int(w) for w in sys.argv[1:]] or [2, 1]:
        with tempfile.TemporaryDirectory() as out:
            start = time.perf_counter()
            study = run_paper_study(out, workers=workers)
            elapsed = time.perf_counter() - start
        print(f"paper study, {workers} worker(s): {elapsed:.1f} s, {len(study.files)} files "
              "(target <= 60 s)")
    peak_mib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"peak resident memory of the main process: {peak_mib:.0f} MiB")


if __name__ == "__main__":
    main()
