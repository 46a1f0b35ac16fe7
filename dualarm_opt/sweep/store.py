"""A sweep's output folder, written task by task so that an interruption loses little.

Layout of ``DIR``:

- ``tasks/<key>.parquet``: one file per finished task, written atomically the
  moment its result arrives (the rows of ``results.parquet`` for that task).
  ``--resume`` skips the tasks whose file exists.
- ``summary.csv``: one row per task and criterion, appended as results
  arrive, then rewritten in task order at the end.
- ``results.parquet``: one row per task and candidate (a failed task: one
  row with empty candidate columns), gathered from ``tasks/`` at the end.
- ``spec.toml``: a copy of the spec, when it came from a file.
- ``sweep.json``: the fingerprint of the spec's tasks, so that ``--resume``
  refuses a folder that holds another spec's sweep.

On ``--resume`` a damaged ``tasks/*.parquet`` (truncated, emptied, not
Parquet) is removed and its task runs again, with a
:class:`.SweepStoreWarning` saying so; a damaged ``summary.csv`` (not UTF-8, a
wrong header) is rebuilt from ``tasks/``.

Columns of ``results.parquet``: ``task`` (key), ``index``, one per axis (named
as in the spec), ``trajectory``, ``solver``, ``seed``, ``status`` (``ok`` or
``failed``), ``error``, ``time_s``, then per candidate ``joints`` (1-based,
space-separated), ``labels``, ``score``, for each criterion its value
(named as the criterion, in the units of
:data:`~dualarm_opt.selection.criteria.CRITERION_UNITS`) and ``rank_<criterion>``,
``pareto`` and ``recommended``.

Columns of ``summary.csv``: one per axis, ``trajectory``, ``solver``,
``seed``, ``criterion``, ``best_joints`` (the rank-1 schemes, ties joined by
``|``), ``best_value``, ``status``, ``error``, then ``recommended_joints``,
``pareto_joints`` (joined by ``|``), ``task`` and ``time_s``.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

from dualarm_opt.exceptions import OutputPathError
from dualarm_opt.outputs import csv_text, write_atomic
from dualarm_opt.sweep.spec import SweepSpec, Task
from dualarm_opt.sweep.task import TaskResult, best_by_criterion

TASKS = "tasks"
SUMMARY = "summary.csv"
RESULTS = "results.parquet"
FINGERPRINT = "sweep.json"


class SweepStoreWarning(UserWarning):
    """A stored result was damaged and its task runs again."""


def spec_fingerprint(spec: SweepSpec) -> str:
    """A hash of every task key of ``spec``, in order: equal for equal sweeps."""
    return hashlib.sha256(" ".join(t.key for t in spec.tasks()).encode()).hexdigest()


def results_schema(spec: SweepSpec) -> pa.Schema:
    """The Parquet schema of a spec's results (see the module docstring)."""
    fields = [pa.field("task", pa.string()), pa.field("index", pa.int64()),
              *(pa.field(name, pa.float64()) for name in spec.axis_names),
              pa.field("trajectory", pa.string()), pa.field("solver", pa.string()),
              pa.field("seed", pa.int64()), pa.field("status", pa.string()),
              pa.field("error", pa.string()), pa.field("time_s", pa.float64()),
              pa.field("joints", pa.string()), pa.field("labels", pa.string()),
              pa.field("score", pa.int64())]
    for name in spec.criteria:
        fields += [pa.field(name, pa.float64()), pa.field(f"rank_{name}", pa.int64())]
    fields += [pa.field("pareto", pa.bool_()), pa.field("recommended", pa.bool_())]
    return pa.schema(fields)


def summary_columns(spec: SweepSpec) -> list[str]:
    """The columns of ``summary.csv``."""
    return [*spec.axis_names, "trajectory", "solver", "seed", "criterion", "best_joints",
            "best_value", "status", "error", "recommended_joints", "pareto_joints", "task",
            "time_s"]


def _task_fields(task: Task) -> dict[str, Any]:
    return {**dict(task.design), "trajectory": task.trajectory.name, "solver": task.solver,
            "seed": task.seed}


def result_rows(result: TaskResult) -> list[dict[str, Any]]:
    """The Parquet rows of one task."""
    head = {"task": result.task.key, "index": result.task.index, **_task_fields(result.task),
            "status": result.status, "error": result.error, "time_s": result.time_s}
    return [{**head, **row} for row in result.rows] or [head]


def summary_rows(rows: Sequence[dict[str, Any]], spec: SweepSpec) -> list[dict[str, Any]]:
    """The summary rows (one per criterion) of one task's Parquet rows."""
    head = rows[0]
    ok = head["status"] == "ok"
    fields = {k: head[k] for k in (*spec.axis_names, "trajectory", "solver", "seed")}
    out = []
    for name in spec.criteria:
        best, value = best_by_criterion(rows, name) if ok else ("", None)
        out.append({
            **fields, "criterion": name, "best_joints": best, "best_value": value,
            "status": head["status"], "error": head["error"],
            "recommended_joints": next((r["joints"] for r in rows if r.get("recommended")), ""),
            "pareto_joints": "|".join(r["joints"] for r in rows if r.get("pareto")),
            "task": head["task"], "time_s": head["time_s"]})
    return out


def _is_utf8_with_header(data: bytes, header: bytes) -> bool:
    try:
        data.decode("utf-8")
    except UnicodeDecodeError:
        return False
    return data.startswith(header)


class SweepStore:
    """The output folder of one sweep (see the module docstring).

    Raises :class:`~dualarm_opt.exceptions.OutputPathError`, before any task
    runs, when ``out`` holds files that are not a sweep's, or holds a sweep
    and ``resume`` is False.
    """

    def __init__(self, out: str | Path, spec: SweepSpec, *, resume: bool) -> None:
        self.out = Path(out)
        self.spec = spec
        self.schema = results_schema(spec)
        self.columns = summary_columns(spec)
        if self.out.exists() and not self.out.is_dir():
            raise OutputPathError(f"cannot write the sweep into {self.out}: it is a file")
        present = set(p.name for p in self.out.iterdir()) if self.out.is_dir() else set()
        ours = {TASKS, SUMMARY, RESULTS, "spec.toml", FINGERPRINT}
        if present - ours and not (present & ours):
            raise OutputPathError(f"{self.out} holds other files; choose an empty or new "
                                  "folder for the sweep")
        if TASKS in present and not resume:
            raise OutputPathError(f"{self.out} already holds a sweep; resume it (resume=True) "
                                  "or choose another folder", parameter="resume")
        existing = next(p for p in (self.out, *self.out.parents) if p.exists())
        if not os.access(existing, os.W_OK):
            raise OutputPathError(f"cannot write the sweep into {self.out}: {existing} is not "
                                  "writable")
        self.fingerprint = spec_fingerprint(spec)
        if TASKS in present:
            self._check_same_spec()

    def _check_same_spec(self) -> None:
        """Refuse to resume a folder whose sweep is not this spec's."""
        path = self.out / FINGERPRINT
        try:
            stored = json.loads(path.read_text(encoding="utf-8"))["fingerprint"]
        except (OSError, ValueError, KeyError, TypeError):
            raise OutputPathError(
                f"{path} is missing or damaged, so this folder's sweep cannot be matched to "
                f"{self.spec.source or 'this spec'}; run it into a new folder") from None
        if stored != self.fingerprint:
            raise OutputPathError(
                f"{self.out} holds another sweep: its tasks are not those of "
                f"{self.spec.source or 'this spec'}; choose another folder to run this one")

    def create(self) -> None:
        """Create the folder, copy the spec and start the summary (if not there yet)."""
        spec = self.spec
        try:
            (self.out / TASKS).mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise OutputPathError(f"cannot create {self.out / TASKS}: {exc.strerror}") from None
        if not (self.out / FINGERPRINT).exists():
            write_atomic(self.out / FINGERPRINT,
                         json.dumps({"fingerprint": self.fingerprint,
                                     "n_tasks": spec.n_tasks}, indent=2) + "\n")
        if spec.source and not (self.out / "spec.toml").exists():
            shutil.copyfile(spec.source, self.out / "spec.toml")
        summary = self.out / SUMMARY
        header = csv_text([], self.columns).encode()
        if not summary.is_file() or not _is_utf8_with_header(summary.read_bytes(), header):
            self._rebuild_summary()

    def _rebuild_summary(self) -> None:
        """The summary of every stored task (the rest is appended as it arrives)."""
        lines = [line for part in sorted((self.out / TASKS).glob("*.parquet"))
                 for line in summary_rows(pq.read_table(part, schema=self.schema).to_pylist(),
                                          self.spec)]
        write_atomic(self.out / SUMMARY, csv_text(lines, self.columns))

    def done(self) -> set[str]:
        """Keys of the tasks whose results are stored.

        A stored file that cannot be read back whole is removed, with a
        :class:`.SweepStoreWarning`, so that its task runs again.
        """
        folder = self.out / TASKS
        keys = set()
        for part in sorted(folder.glob("*.parquet")) if folder.is_dir() else ():
            if not part.is_file():
                raise OutputPathError(f"{part} is not a file; remove it to run its task again")
            problem = self._damage(part)
            if problem is None:
                keys.add(part.stem)
                continue
            part.unlink()
            warnings.warn(f"{part} is damaged ({problem}); its task runs again",
                          SweepStoreWarning, stacklevel=2)
        return keys

    def _damage(self, part: Path) -> str | None:
        """Why the stored task file ``part`` cannot be used, or None."""
        try:
            table = pq.read_table(part, schema=self.schema)
        except (OSError, pa.ArrowException) as exc:
            return str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        if table.num_rows == 0 or table["task"][0].as_py() != part.stem:
            return "it holds no rows of its task"
        return None

    def add(self, result: TaskResult) -> list[dict[str, Any]]:
        """Store one task's result (its Parquet file, then its summary lines); return its rows."""
        rows = result_rows(result)
        if result.persistent:
            sink = pa.BufferOutputStream()
            pq.write_table(pa.Table.from_pylist(rows, schema=self.schema), sink)
            write_atomic(self.out / TASKS / f"{result.task.key}.parquet",
                         sink.getvalue().to_pybytes())
        with open(self.out / SUMMARY, "a", encoding="utf-8") as f:
            f.write(csv_text(summary_rows(rows, self.spec), self.columns, header=False))
            f.flush()
        return rows

    def finish(self, tasks: Sequence[Task],
               unstored: Sequence[TaskResult]) -> list[dict[str, Any]]:
        """Gather every task's rows in task order into ``results.parquet`` and ``summary.csv``.

        ``unstored`` are this run's cluster failures, which have no file.
        Returns the summary rows.
        """
        lost = {r.task.key: r for r in unstored}
        tables = []
        for task in tasks:
            part = self.out / TASKS / f"{task.key}.parquet"
            if part.exists():
                tables.append(pq.read_table(part, schema=self.schema))
            elif task.key in lost:
                tables.append(pa.Table.from_pylist(result_rows(lost[task.key]),
                                                   schema=self.schema))
        table = pa.concat_tables(tables) if tables else self.schema.empty_table()
        sink = pa.BufferOutputStream()
        pq.write_table(table, sink)
        write_atomic(self.out / RESULTS, sink.getvalue().to_pybytes())
        rows = table.to_pylist()
        by_task: dict[str, list[dict[str, Any]]] = {}
        for row in rows:
            by_task.setdefault(row["task"], []).append(row)
        summary = [line for task_rows in by_task.values()
                   for line in summary_rows(task_rows, self.spec)]
        write_atomic(self.out / SUMMARY, csv_text(summary, self.columns))
        return summary
