"""Every figure the library draws, as :class:`matplotlib.figure.Figure` objects made without pyplot.

- :mod:`~dualarm_opt.figures.trajectory`: a trajectory solve: the planned and
  reached paths, joint motion, the limbs;
- :mod:`~dualarm_opt.figures.selection`: a selection: Q per candidate, the
  trade-offs between criteria;
- :mod:`~dualarm_opt.figures.dynamics`: a scheme's actuator forces against their speeds;
- :mod:`~dualarm_opt.figures.design`: a design grid's criterion around the optimum;
- :mod:`~dualarm_opt.figures.sweep`: a sweep's best scheme over two axes;
- :mod:`~dualarm_opt.figures.saving`: figures drawn and saved over worker processes;
- :mod:`~dualarm_opt.figures.robot`: the robot drawn, a scheme's motors marked, its
  motion as a strip and an animation;
- :mod:`~dualarm_opt.figures.margins`: the candidates' actuation margins along a path.

The paper study and a sweep draw their figures as they write their folders;
the command line draws those of ``dynamics --plot`` and ``design --grid``.
Importing this package imports no matplotlib; its modules do.
"""
