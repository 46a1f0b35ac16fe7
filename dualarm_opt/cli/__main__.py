"""``python -m dualarm_opt.cli``: the command line, as ``dualarm-opt``."""

import sys

from dualarm_opt.cli.main import main

sys.exit(main())
