"""The command line's progress display: one tqdm bar per stage of a workflow."""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager

from tqdm import tqdm

from dualarm_opt.interrupts import check


@contextmanager
def progress_bar(total: int | None, description: str,
                 unit: str = "pt") -> Iterator[Callable[[int], None]]:
    """A tqdm progress bar on stderr (hidden when stderr is not a terminal).

    Each step is a checkpoint for a Ctrl-C that a solver swallowed. A
    :class:`~dualarm_opt.app.progress.Progress` of the workflows.
    """
    with tqdm(total=total, desc=description, unit=unit, file=sys.stderr, disable=None,
              leave=False) as bar:

        def step(_index: int) -> None:
            check()
            bar.update(1)

        yield step
