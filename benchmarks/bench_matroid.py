"""Benchmark of the schemes found without enumeration: the best and the top 10 at scale.

Six Panda arms holding one platform (``tests/data/six_panda.toml``: 42
joints, mobility 12, C(42, 12) = 1.1e10 actuated sets, 21^6 = 8.6e7 with
2 actuators per arm) at home. Prints, for every scheme competing (greedy)
and for 2 per arm (intersection), the median time of the best and of the
top 10, warm (the mechanism built, the call repeated) and in a whole fresh
process (start, import, the mechanism's build, the four rankings); the peak
memory (tracemalloc of the warm calls, the fresh process's peak resident
size). Checks: the rankings equal the exhaustive ones where the enumeration
can run (the paper robot and the dual Panda at their reference
configurations, every set; three of the six Pandas, 293,930 sets), and on
the six Pandas a one-swap certificate (no single exchange improves the
best: a proof for a matroid's best basis; none outranks the tenth unlisted)
and a sampled check (random valid sets never outrank the tenth unlisted),
with the sampled counts. Targets: best and top 10 within 1 s and 1 GiB.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np
from figures import median_time, record

from dualarm_opt.mechanism import Mechanism, get_mechanism, get_study_defaults, load_mechanism
from dualarm_opt.report.schemes import best_schemes
from dualarm_opt.schemes import (
    LinearMatroid,
    best_by_score,
    enumerate_chain_schemes,
    enumerate_schemes,
    estimate_scheme_count,
    mechanism_chain,
    scheme_matroid,
    tie_keys,
)

SIX_PANDA = Path(__file__).parent.parent / "tests" / "data" / "six_panda.toml"
#: Repeats of each warm timing, and fresh processes timed.
REPEAT, PROCESSES = 21, 5
#: Random sets of the sampled check, per mode.
SAMPLES = 200_000
#: The fresh process: everything from the import on, its phases timed, its peak memory.
FRESH = f"""
import json, resource, time
start = time.perf_counter()
from dualarm_opt.mechanism import load_mechanism
from dualarm_opt.schemes import best_by_score
imported = time.perf_counter()
six = load_mechanism({str(SIX_PANDA)!r})
q = six.home_configuration
built = time.perf_counter()
ranked = {{}}
for per_limb in (None, 2):
    for k in (1, 10):
        a = time.perf_counter()
        best_by_score(six, q, k=k, per_limb=per_limb)
        ranked[f"{{per_limb}}-{{k}}"] = time.perf_counter() - a
print(json.dumps({{"import": imported - start, "build": built - imported, "ranked": ranked,
                  "maxrss_kib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss}}))
"""


def fresh_processes() -> tuple[float, dict[str, float], float]:
    """Median wall time of a fresh process, median phases, largest peak resident size [MiB]."""
    walls, runs = [], []
    for _ in range(PROCESSES):
        start = time.perf_counter()
        out = subprocess.run([sys.executable, "-c", FRESH], check=True, capture_output=True,
                             text=True).stdout
        walls.append(time.perf_counter() - start)
        runs.append(json.loads(out.splitlines()[-1]))
    phases = {"import": statistics.median(r["import"] for r in runs),
              "build": statistics.median(r["build"] for r in runs)}
    for key in runs[0]["ranked"]:
        phases[key] = statistics.median(r["ranked"][key] for r in runs)
    return statistics.median(walls), phases, max(r["maxrss_kib"] for r in runs) / 1024


def warm(six: Mechanism, q: np.ndarray) -> None:
    """Warm medians and tracemalloc peaks of the best and the top 10, both modes."""
    for per_limb, mode in ((None, "every scheme, greedy"), (2, "2 per arm, intersection")):
        for k in (1, 10):
            seconds = median_time(lambda k=k, p=per_limb: best_by_score(six, q, k=k, per_limb=p),
                                  REPEAT)
            tracemalloc.start()
            result = best_by_score(six, q, k=k, per_limb=per_limb)
            peak = tracemalloc.get_traced_memory()[1] / 2**20
            tracemalloc.stop()
            what = "best" if k == 1 else "top 10"
            record(f"six Pandas, {what} ({mode}), warm", seconds, "s", 1.0)
            print(f"six Pandas, {what:6} ({mode}): {seconds * 1e3:7.2f} ms warm, "
                  f"{result.parts_solved} parts, tracemalloc peak {peak:.2f} MiB "
                  f"(target <= 1 s, 1 GiB)")
            print(f"    best {result.schemes[0]}, last {result.schemes[-1]}, decision gap "
                  f"{result.decision_gap.largest_singular:.1e} / "
                  f"{result.decision_gap.smallest_regular:.1e}")


def one_swap_ok(matroid: LinearMatroid, keys: tuple[int, ...], ranked: list[tuple[int, ...]],
                limbs: list[int] | None) -> bool:
    """Whether no basis one exchange (within a limb) from a listed one is better yet unlisted."""
    last, listed = sum(keys[e] for e in ranked[-1]), set(ranked)
    for basis in ranked:
        for out in basis:
            for into in set(range(matroid.n_elements)) - set(basis):
                if limbs is not None and limbs[out] != limbs[into]:
                    continue
                swapped = tuple(sorted({*basis, into} - {out}))
                if (sum(keys[e] for e in swapped) > last and swapped not in listed
                        and matroid.is_basis(swapped)):
                    return False
    return True


def sampled_ok(matroid: LinearMatroid, keys: tuple[int, ...], ranked: list[tuple[int, ...]],
               counts: list[int] | None, rng: np.random.Generator) -> tuple[bool, int]:
    """Whether no random valid set outranks the tenth unlisted; how many were valid."""
    n, r = matroid.n_elements, matroid.rank
    if counts is None:
        sets = np.sort(np.argsort(rng.random((SAMPLES, n)), axis=1)[:, :r], axis=1)
    else:
        size = n // len(counts)
        sets = np.sort(np.concatenate(
            [np.argsort(rng.random((SAMPLES, size)), axis=1)[:, :c] + i * size
             for i, c in enumerate(counts)], axis=1), axis=1)
    valid = sets[matroid.smallest_singular_values(sets) > matroid.rtol]
    key = np.array(keys, dtype=object)
    totals = key[valid].sum(axis=1)
    last, listed = sum(keys[e] for e in ranked[-1]), set(ranked)
    better = [tuple(int(e) for e in s) for s, t in zip(valid, totals, strict=True) if t >= last]
    return all(s in listed for s in better), int(valid.shape[0])


def checks_at_scale(six: Mechanism, q: np.ndarray) -> None:
    """The one-swap certificate, the sampled check and the sampled counts of the six Pandas."""
    matroid, keys = scheme_matroid(six, q), tie_keys(six.joint_scores)
    limbs = np.repeat(np.arange(6), 7).tolist()
    rng = np.random.default_rng(20261224)
    for per_limb in (None, 2):
        ranked = [s.positions for s in best_by_score(six, q, k=10, per_limb=per_limb).schemes]
        swap = one_swap_ok(matroid, keys, ranked, None if per_limb is None else limbs)
        sampled, valid = sampled_ok(matroid, keys, ranked,
                                    None if per_limb is None else [2] * 6, rng)
        count = estimate_scheme_count(six, q, per_limb=per_limb, samples=SAMPLES, seed=1)
        mode = "every scheme" if per_limb is None else "2 per arm"
        print(f"six Pandas, {mode}: one-swap check {'passes' if swap else 'FAILS'}, sampled "
              f"check ({valid:,} valid of {SAMPLES:,} random sets) "
              f"{'passes' if sampled else 'FAILS'}; valid sets about {count.estimate:.4g} "
              f"+- {count.standard_error:.2g} (95 %: {count.low:.4g} to {count.high:.4g}) of "
              f"{count.population:,}")


def exhaustive_checks() -> None:
    """The rankings against the exhaustive ones, with the times of both."""
    for name in ("paper", "dual-panda"):
        m = get_mechanism(name)
        q = m.configuration(get_study_defaults(name).reference_configuration)
        result = enumerate_schemes(m, q)
        enumerated = median_time(lambda m=m, q=q: enumerate_schemes(m, q), REPEAT)
        for per_limb, pool in ((None, result.valid), (4, result.balanced)):
            ranked = best_schemes(pool, len(pool))
            found = best_by_score(m, q, k=10, per_limb=per_limb)
            whole = best_by_score(m, q, k=len(pool), per_limb=per_limb)
            seconds = median_time(lambda m=m, q=q, p=per_limb: best_by_score(m, q, k=10,
                                                                            per_limb=p), REPEAT)
            same = list(found.schemes) == ranked[:10] and list(whole.schemes) == ranked
            print(f"{name}, {'every scheme' if per_limb is None else '4 per arm'}: top 10 "
                  f"{seconds * 1e3:.2f} ms against the enumeration's {enumerated * 1e3:.2f} ms; "
                  f"top 10 and all {len(pool)} equal the exhaustive ranking: {same}")
    three_pandas()


def three_pandas() -> None:
    """Arms 1, 2 and 4 of the six: every one of the C(21, 9) = 293,930 sets enumerated."""
    six = load_mechanism(SIX_PANDA)
    m = Mechanism("three-panda", [six.limbs[i] for i in (0, 1, 3)])
    q = m.home_configuration
    start = time.perf_counter()
    result = enumerate_chain_schemes(mechanism_chain(m, q), m.joint_scores, per_limb=3,
                                     min_score=0, balanced_only=False)
    enumerated = time.perf_counter() - start
    for per_limb, pool in ((None, result.valid), (3, result.balanced)):
        start = time.perf_counter()
        found = best_by_score(m, q, k=10, per_limb=per_limb)
        seconds = time.perf_counter() - start
        same = list(found.schemes) == best_schemes(pool, 10)
        print(f"three Pandas, {'every scheme' if per_limb is None else '3 per arm'}: top 10 "
              f"{seconds * 1e3:.1f} ms against the enumeration's {enumerated:.1f} s "
              f"({result.n_subsets:,} sets, gap ratio {result.gap.ratio:.2g}); equal to the "
              f"exhaustive ranking: {same}")


def main() -> None:
    print("load average (1, 5, 15 min) at the start: " + ", ".join(f"{v:.2f}"
                                                               for v in os.getloadavg()))
    start = time.perf_counter()
    six = load_mechanism(SIX_PANDA)
    q = six.home_configuration
    print(f"six Pandas built in {time.perf_counter() - start:.2f} s: {six.n_joints} joints, "
          f"mobility {mechanism_chain(six, q).mobility}")
    warm(six, q)
    wall, phases, rss = fresh_processes()
    record("six Pandas, best and top 10 of both modes, fresh process", wall, "s", None)
    print(f"fresh process (median of {PROCESSES}): {wall:.2f} s wall, of which import "
          f"{phases['import']:.2f} s, building the six arms {phases['build']:.2f} s, best "
          f"{phases['None-1'] * 1e3:.1f} ms and top 10 {phases['None-10'] * 1e3:.1f} ms (every "
          f"scheme), best {phases['2-1'] * 1e3:.1f} ms and top 10 {phases['2-10'] * 1e3:.1f} ms "
          f"(2 per arm, the first calls); peak resident {rss:.0f} MiB (target <= 1024)")
    record("six Pandas, fresh process peak resident memory", rss, "MiB", 1024.0)
    checks_at_scale(six, q)
    exhaustive_checks()
    print("load average (1, 5, 15 min) at the end: " + ", ".join(f"{v:.2f}"
                                                             for v in os.getloadavg()))


if __name__ == "__main__":
    main()
