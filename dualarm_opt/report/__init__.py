"""What the commands print and write: JSON, text tables and CSV rows.

One module per command (:mod:`~dualarm_opt.report.schemes`,
:mod:`~dualarm_opt.report.ik`, :mod:`~dualarm_opt.report.selection`,
:mod:`~dualarm_opt.report.statics`, :mod:`~dualarm_opt.report.dynamics`,
:mod:`~dualarm_opt.report.home`, :mod:`~dualarm_opt.report.solve_rate`,
:mod:`~dualarm_opt.report.sweep`, :mod:`~dualarm_opt.report.design`,
:mod:`~dualarm_opt.report.cache`). Each
turns results into output and computes nothing the library does not; the
figures are :mod:`dualarm_opt.figures`', the paper study's report
:mod:`dualarm_opt.paper`'s.
"""
