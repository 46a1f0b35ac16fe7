"""The command line ``dualarm-opt`` (:mod:`~dualarm_opt.cli.main`).

- :mod:`~dualarm_opt.cli.main`: :func:`main`, every command of limbs-and-platform
  mechanisms, and how errors, warnings and signals end a run;
- :mod:`~dualarm_opt.cli.trees`: the commands on a tree with loop closures
  (a robot folder or a tree file): ``schemes``, ``home``, ``ik``, ``select`` and ``fk``;
- :mod:`~dualarm_opt.cli.drawing`: ``draw``, the robot's picture and its motion.
"""

from dualarm_opt.arguments import build_parser
from dualarm_opt.cli.main import OPTIONS, main, option_message

__all__ = ["OPTIONS", "build_parser", "main", "option_message"]
