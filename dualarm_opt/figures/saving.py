"""Figures drawn and saved in parallel processes.

A study's figures are independent of each other and cost about half a
second each in matplotlib, most of it layout and rasterising, so they are
drawn over the study's worker processes. The processes are forked, so a
figure's data reaches them without pickling; where ``fork`` is not available
(Windows) or one worker is asked for, they are drawn in this process. The
figures are :class:`~matplotlib.figure.Figure` objects made without pyplot,
so no GUI backend is involved in either case.
"""

from __future__ import annotations

import io
import multiprocessing
import signal
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from matplotlib.figure import Figure

#: Resolution of the saved PNG files [dots per inch].
FIGURE_DPI = 110


@dataclass(frozen=True)
class FigureJob:
    """One figure: how to draw it and the file to save it to.

    ``draw`` gives a figure (saved as a PNG file) or the bytes of a file it
    drew itself (an animation).
    """

    draw: Callable[[], Figure | bytes]
    path: Path


def file_bytes(drawn: Figure | bytes) -> bytes:
    """A drawn figure as a PNG file's bytes at :data:`FIGURE_DPI`, or the bytes given."""
    if isinstance(drawn, bytes):
        return drawn
    buffer = io.BytesIO()
    drawn.savefig(buffer, format="png", dpi=FIGURE_DPI)
    return buffer.getvalue()


#: The jobs of the current :func:`save_figures` call, read by the forked processes.
_JOBS: Sequence[FigureJob] = ()


def _save(index: int) -> None:
    """Draw job ``index`` of :data:`_JOBS` and save it."""
    job = _JOBS[index]
    job.path.write_bytes(file_bytes(job.draw()))


def _init_process() -> None:
    """Ctrl-C is the main process's to handle; SIGTERM ends the process (as the solve workers)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def save_figures(jobs: Sequence[FigureJob], workers: int = 1) -> None:
    """Draw and save every figure, over ``workers`` forked processes when there are more.

    The jobs are handed out in the order given, one at a time, so listing the
    slowest first balances the processes. A failing figure raises its error here.
    """
    global _JOBS
    if workers <= 1 or len(jobs) <= 1 or "fork" not in multiprocessing.get_all_start_methods():
        for job in jobs:
            job.path.write_bytes(file_bytes(job.draw()))
        return
    _JOBS = jobs
    pool = multiprocessing.get_context("fork").Pool(min(workers, len(jobs)), _init_process)
    try:
        for _ in pool.imap_unordered(_save, range(len(jobs))):
            pass
        pool.close()
    finally:
        pool.terminate()
        pool.join()
        _JOBS = ()
