"""Built-in mechanisms by name, and mechanism files by path."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from dualarm_opt.exceptions import UnknownNameError
from dualarm_opt.mechanism.dual_panda import dual_panda_mechanism
from dualarm_opt.mechanism.file import load_mechanism
from dualarm_opt.mechanism.mechanism import Mechanism
from dualarm_opt.mechanism.paper import paper_mechanism
from dualarm_opt.mechanism.stewart import stewart_mechanism

#: Built-in mechanisms: name -> builder with default parameters.
BUILTIN_MECHANISMS: dict[str, Callable[[], Mechanism]] = {
    "paper": paper_mechanism,
    "dual-panda": dual_panda_mechanism,
    "stewart": stewart_mechanism,
}


def get_mechanism(spec: str | Path) -> Mechanism:
    """A built-in mechanism by name (see :data:`BUILTIN_MECHANISMS`) or a file ``FILE.toml``."""
    if str(spec) in BUILTIN_MECHANISMS:
        return BUILTIN_MECHANISMS[str(spec)]()
    if str(spec).endswith(".toml"):
        return load_mechanism(spec)
    raise UnknownNameError("mechanism", str(spec), [*BUILTIN_MECHANISMS, "FILE.toml"])
