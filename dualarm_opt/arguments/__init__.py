"""The command line's arguments: the parser of ``dualarm-opt`` and the values of its options.

Every option value is checked here, before any work: a bad one ends with
one line on stderr and exit code 2 (argparse's own errors, or
:class:`~dualarm_opt.arguments.values.CliError`).

- :mod:`~dualarm_opt.arguments.parser`: the parser, its commands in three
  families (:mod:`~dualarm_opt.arguments.analyses`,
  :mod:`~dualarm_opt.arguments.studies`, :mod:`~dualarm_opt.arguments.tools`)
  and the options they share (:mod:`~dualarm_opt.arguments.options`);
- :mod:`~dualarm_opt.arguments.trees`: the options of a robot folder;
- :mod:`~dualarm_opt.arguments.types`: the argparse types of single values;
- :mod:`~dualarm_opt.arguments.values`: the values built from the options.
"""

from dualarm_opt.arguments.parser import build_parser
from dualarm_opt.arguments.studies import MAX_GRID_PER_AXIS
from dualarm_opt.arguments.trees import check_limb_options, tree_options
from dualarm_opt.arguments.types import NEGATIVE_NUMBERS
from dualarm_opt.arguments.values import (
    CliError,
    motors_of,
    name_list,
    payload_of,
    pso_options,
    scheme_joints,
    weights_of,
)

__all__ = [
    "MAX_GRID_PER_AXIS",
    "NEGATIVE_NUMBERS",
    "CliError",
    "build_parser",
    "check_limb_options",
    "motors_of",
    "name_list",
    "payload_of",
    "pso_options",
    "scheme_joints",
    "tree_options",
    "weights_of",
]
