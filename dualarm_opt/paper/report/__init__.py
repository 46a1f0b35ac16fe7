"""The paper study's report, ``report.md``, section by section.

- :mod:`~dualarm_opt.paper.report.document`: the whole report: the summary,
  the glossary, the sections on the paper's own results (schemes, IK,
  Table 1), the deviations and the run;
- :mod:`~dualarm_opt.paper.report.beyond`: the section "Beyond the paper": the
  candidates' loads and margins under a payload;
- :mod:`~dualarm_opt.paper.report.dynamics`: the section "Dynamics": their
  actuator forces with masses and motors.
"""
