"""The application layer: each command's workflow, a function of typed options.

It sits between the domain packages and the command line. A workflow opens
the mechanism a command names with its study defaults
(:mod:`~dualarm_opt.app.study`), applies the defaults where the options leave
a choice open, runs the analysis and returns a typed result; it shows its
progress through the display its caller gives (:mod:`~dualarm_opt.app.progress`).
The command line parses its arguments into the options, prints and writes the
results, and names its own options in the errors.

- :mod:`~dualarm_opt.app.study` and :mod:`~dualarm_opt.app.progress`: what
  every workflow opens and shows;
- :mod:`~dualarm_opt.app.schemes_run`, :mod:`~dualarm_opt.app.ik_run`,
  :mod:`~dualarm_opt.app.dynamics_run`, :mod:`~dualarm_opt.app.solve_rate_run`,
  :mod:`~dualarm_opt.app.select_run`, :mod:`~dualarm_opt.app.statics_run`,
  :mod:`~dualarm_opt.app.home_run`, :mod:`~dualarm_opt.app.design_run`,
  :mod:`~dualarm_opt.app.paper_run`: one workflow each.

The modules are imported one by one, so that a command loads its own
workflow only (the paper's imports matplotlib, the design's the design package).
"""
