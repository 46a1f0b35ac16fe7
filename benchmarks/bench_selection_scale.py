"""Benchmark of the selection at scale: the Stewart platform on a 5-point path.

Its 44,868 candidates (every 6-joint actuation, one joint a leg, that is
valid at home) are checked along the path the ``exact`` tracker finds: the
secular screen (:func:`~dualarm_opt.schemes.check_schemes_along`) against
every block's SVD at every point (the check before it), interleaved in one
run, with the same results required (worst points equal, values to 1e-9).
Then the whole :func:`~dualarm_opt.selection.select_scheme` (one ``exact``
run, one worker), for the record.

Target (2-core machine): the check <= 2 s (it took 7 s by SVD).
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable

import numpy as np
from figures import record

from dualarm_opt.mechanism import stewart_mechanism
from dualarm_opt.schemes import (
    check_schemes_along,
    conditioning,
    loop_closure,
    on_threads,
    reference_twists,
    scale_twists,
    scheme_joint_sets,
)
from dualarm_opt.selection import select_scheme
from dualarm_opt.trajectory import line

REPEAT = 3


def timed(call: Callable[[], object]) -> tuple[float, object]:
    """Wall-clock time [s] of one call, and its result."""
    start = time.perf_counter()
    out = call()
    return time.perf_counter() - start, out


def main() -> None:
    stewart = stewart_mechanism()
    path = line([0.0, 0.0, 600.0], [50.0, 30.0, 640.0], n_points=5, name="stewart-lift-5")
    selections = [timed(lambda: select_scheme(stewart, path, solvers=("exact",), workers=1))
                  for _ in range(REPEAT)]
    result = selections[0][1]
    candidates, q = result.candidates, result.reference.ik.q
    twists = reference_twists(stewart, q)
    k = scale_twists(loop_closure([twists[:, :, c] for c in stewart.limb_slices]),
                     stewart.characteristic_length_mm, stewart.prismatic)
    passive = scheme_joint_sets(stewart, candidates)[1]

    def every_svd() -> np.ndarray:  # the check before the screen: every block, on threads
        chunks = [passive[a : a + 1024] for a in range(0, len(passive), 1024)]
        return np.concatenate(on_threads(lambda c: conditioning(k, c), chunks), axis=1)

    screened, svd = [], []
    for _ in range(REPEAT):  # interleaved: both see the same machine
        screened.append(timed(lambda: check_schemes_along(stewart, candidates, q)))
        svd.append(timed(every_svd))
    checks, every = screened[0][1], svd[0][1]
    worst = every.min(axis=0)
    same_points = [c.worst_index for c in checks] == every.argmin(axis=0).tolist()
    values = np.array([c.worst_conditioning for c in checks])
    deviation = float(np.max(np.abs(values - worst) / np.maximum(worst, 1e-300)))
    t_screen = statistics.median(t for t, _ in screened)
    t_svd = statistics.median(t for t, _ in svd)
    t_select = statistics.median(t for t, _ in selections)
    print(f"Stewart, {len(candidates)} candidates along {len(q)} configurations:")
    print(f"  check, secular screen: median {t_screen:.2f} s (target <= 2 s)")
    print(f"  every block's SVD:     median {t_svd:.2f} s; ratio {t_screen / t_svd:.3f}")
    print(f"  same worst points: {same_points}; largest relative difference {deviation:.1e}")
    print(f"  whole selection (exact, one worker): median {t_select:.2f} s")
    record("Stewart check of the candidates along 5 points", t_screen, "s", 2.0)
    record("Stewart check, ratio to every block's SVD", t_screen / t_svd, "", None)
    record("Stewart selection on the 5-point path", t_select, "s", None)


if __name__ == "__main__":
    main()
