"""How a workflow shows its progress: a display its caller opens for each stage.

A workflow of :mod:`dualarm_opt.app` runs stages (a home search, a
trajectory's solve, a grid); for each it opens a display of the stage's total
steps through a :class:`Progress` its caller gives, and calls the step
function once per step. The command line gives progress bars; a library
caller gives nothing (:func:`no_progress`) or its own.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import AbstractContextManager, contextmanager
from typing import Protocol


class Progress(Protocol):
    """Opens the display of one stage: its total steps (None: unknown), what it is, its unit.

    The context gives the function the workflow calls once per step (with
    the step's index).
    """

    def __call__(self, total: int | None, description: str,
                 unit: str = "pt") -> AbstractContextManager[Callable[[int], None]]:
        """The display of ``total`` steps of ``description``, counted in ``unit``."""


@contextmanager
def no_progress(total: int | None, description: str,
                unit: str = "pt") -> Iterator[Callable[[int], None]]:
    """A :class:`Progress` that shows nothing: every workflow's default."""
    yield _ignored


def _ignored(_index: int) -> None:
    """A step nobody shows."""
