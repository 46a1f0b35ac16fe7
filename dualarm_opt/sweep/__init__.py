"""Design studies at scale: parameter sweeps of scheme selection on Dask.

A sweep spec (TOML, :mod:`dualarm_opt.sweep.spec_file`) names a mechanism, axes
of its parameters, trajectories, solvers, seeds, a payload and criteria; its
tasks are their Cartesian product, each an enumeration, IK and selection
(:mod:`dualarm_opt.sweep.task`), run on a local or remote Dask cluster
(:mod:`dualarm_opt.sweep.run`) and stored task by task
(:mod:`dualarm_opt.sweep.store`), with maps of the best scheme over two axes
(:func:`~dualarm_opt.sweep.run.map_figures`). Importing ``dualarm_opt`` does not import
Dask; this package does.
"""

from dualarm_opt.cluster import SchedulerError
from dualarm_opt.sweep.run import SweepResult, run_sweep
from dualarm_opt.sweep.spec import SweepSpec, SweepSpecError, Task
from dualarm_opt.sweep.spec_file import load_sweep_spec, sweep_spec

__all__ = [
    "SchedulerError",
    "SweepResult",
    "SweepSpec",
    "SweepSpecError",
    "Task",
    "load_sweep_spec",
    "run_sweep",
    "sweep_spec",
]
