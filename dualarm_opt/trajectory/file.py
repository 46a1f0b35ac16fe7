"""Platform poses read from a CSV or JSON file, its size checked before it is parsed."""

from __future__ import annotations

from pathlib import Path
from typing import BinaryIO

import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.exceptions import InputFileError, InvalidInputError
from dualarm_opt.files import number_array, read_csv_rows, read_json
from dualarm_opt.trajectory.bounds import (
    CENTRE_COLUMNS,
    MAX_COORDINATE_MM,
    MAX_POINTS,
    MAX_ROTATION_VECTOR_RAD,
    MIN_POINTS,
    ROTATION_COLUMNS,
    _check_min_points,
    _check_point_count,
    check_bounded,
    check_times,
)
from dualarm_opt.trajectory.shapes import from_poses
from dualarm_opt.trajectory.trajectory import DEFAULT_SPEED_MM_S, Trajectory

#: Largest trajectory file [bytes]: 640 bytes for each of
#: :data:`~dualarm_opt.trajectory.bounds.MAX_POINTS` points (a CSV row of seven numbers
#: at full precision has 175; indented JSON about 300). A larger file is refused before
#: it is read.
MAX_FILE_BYTES = 640 * MAX_POINTS
#: The arrival time's column [s] (optional).
TIME_COLUMN = "t_s"
_COLUMNS_HINT = ("a trajectory CSV has the columns x, y, z [mm], optionally rx, ry, rz [rad] "
                 "and t_s [s], in any order")


#: What a trajectory file holds: centres (n, 3) [mm], rotation vectors (n, 3) [rad] or
#: None, arrival times (n,) [s] or None.
_Poses = tuple[FloatArray, FloatArray | None, FloatArray | None]


def _shown(text: str, limit: int = 40) -> str:
    """``text`` for a one-line message: at most ``limit`` characters, non-ASCII escaped."""
    return text[:limit].encode("ascii", "backslashreplace").decode()


def csv_columns(fields: list[str], file: Path) -> dict[str, int]:
    """Each known column's index in a trajectory CSV header, found by name in any order.

    Parameters
    ----------
    fields
        The header's names (stripped).
    file
        The file, for the messages.

    Returns
    -------
    dict
        Column name (:data:`~dualarm_opt.trajectory.bounds.CENTRE_COLUMNS`,
        :data:`~dualarm_opt.trajectory.bounds.ROTATION_COLUMNS`,
        :data:`TIME_COLUMN`) to its 0-based index; only those present.

    Raises
    ------
    ~dualarm_opt.exceptions.InputFileError
        One line naming the file, on an unknown, a repeated or a missing
        column (x, y and z are required; rx, ry, rz come all three or none).
    """
    known = (*CENTRE_COLUMNS, *ROTATION_COLUMNS, TIME_COLUMN)
    got = f"got {_shown(','.join(fields), 80)}"
    index: dict[str, int] = {}
    for k, name in enumerate(fields):
        if name not in known:
            raise InputFileError(f"{file}: unknown column {_shown(name)!r} in the header (column "
                                 f"{k + 1}); {_COLUMNS_HINT}, {got}")
        if name in index:
            raise InputFileError(f"{file}: column {name!r} appears twice in the header (columns "
                                 f"{index[name] + 1} and {k + 1}), {got}")
        index[name] = k
    missing = [c for c in CENTRE_COLUMNS if c not in index]
    rotation = [c for c in ROTATION_COLUMNS if c in index]
    if rotation and len(rotation) < len(ROTATION_COLUMNS):
        missing += [c for c in ROTATION_COLUMNS if c not in index]
    if missing:
        raise InputFileError(f"{file}: the header has no column {missing[0]!r}; {_COLUMNS_HINT}, "
                             f"{got}")
    return index


def _read_csv(file: Path) -> _Poses:
    fields, rows = read_csv_rows(file, "trajectory")
    index = csv_columns(fields, file)
    values = []
    for line_no, row in rows:
        try:
            values.append([float(v) for v in row])
        except ValueError:
            bad = next(v for v in row if not _is_float(v))
            raise InputFileError(f"{file}, line {line_no}: not a number: {bad[:40]!r}") from None
    data = np.array(values, dtype=float).reshape(-1, len(fields))
    lines = [line_no for line_no, _ in rows]
    centres = data[:, [index[c] for c in CENTRE_COLUMNS]]
    check_bounded(centres, MAX_COORDINATE_MM, "mm", "centre coordinates",
                  lambda i, j: f"{file}, line {lines[i]}: {CENTRE_COLUMNS[j]}")
    rotvecs = None
    if ROTATION_COLUMNS[0] in index:
        rotvecs = data[:, [index[c] for c in ROTATION_COLUMNS]]
        check_bounded(rotvecs, MAX_ROTATION_VECTOR_RAD, "rad", "rotation-vector components",
                      lambda i, j: f"{file}, line {lines[i]}: {ROTATION_COLUMNS[j]}")
    times = None
    if TIME_COLUMN in index:
        times = check_times(data[:, index[TIME_COLUMN]], len(rows),
                            lambda i: f"{file}, line {lines[i]}: t_s", f"{file}: t_s")
    return centres, rotvecs, times


def _is_float(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _read_json(file: Path) -> _Poses:
    data = read_json(file, "trajectory")
    if not isinstance(data, dict) or "points" not in data:
        raise InputFileError(f"{file}: needs a key 'points' with [[x, y, z], ...] [mm]")
    points = number_array(data["points"], f"'points' in {file}", 2)
    if points.ndim == 2 and points.shape[1] == 3:
        check_bounded(points, MAX_COORDINATE_MM, "mm", "centre coordinates",
                      lambda i, j: f"{file}: 'points'[{i}][{j}]")
    rotvecs = data.get("rotvecs")
    if rotvecs is not None:
        rotvecs = number_array(rotvecs, f"'rotvecs' in {file}", 2)
        if rotvecs.ndim == 2 and rotvecs.shape[1] == 3:
            check_bounded(rotvecs, MAX_ROTATION_VECTOR_RAD, "rad", "rotation-vector components",
                          lambda i, j: f"{file}: 'rotvecs'[{i}][{j}]")
    times = data.get("t_s")
    if times is not None:
        times = check_times(number_array(times, f"'t_s' in {file}", 1),
                            points.shape[0] if points.ndim else 0,
                            lambda i: f"{file}: 't_s'[{i}]", f"'t_s' in {file}")
    return points, rotvecs, times


def _lines_at_most(handle: BinaryIO, limit: int) -> bool:
    """Whether the file holds at most ``limit`` non-blank lines; reads no further than that."""
    count = 0
    for raw in handle:
        if raw.strip():
            count += 1
            if count > limit:
                return False
    return True


def _brackets_at_most(handle: BinaryIO, limit: int) -> bool:
    """Whether the file holds at most ``limit`` ``[``; reads 1 MiB at a time, stops past it."""
    count = 0
    while chunk := handle.read(1 << 20):
        count += chunk.count(b"[")
        if count > limit:
            return False
    return True


def check_file_size(file: Path) -> None:
    """Refuse a trajectory file with too many points before it is parsed.

    The size first (at most :data:`MAX_FILE_BYTES`), then, streaming and
    stopping at the limit, a CSV's non-blank lines (a header and at most
    :data:`~dualarm_opt.trajectory.bounds.MAX_POINTS` points) or a JSON file's ``[``
    (each point and each rotation vector opens one list, with three more for the lists of
    ``points``, ``rotvecs`` and ``t_s``). A file that cannot be read is left
    to the reader, which says why.

    Raises
    ------
    ~dualarm_opt.exceptions.InputFileError
        One line naming the file and the limit.
    """
    try:
        size = file.stat().st_size if file.is_file() else None
    except OSError:
        return
    if size is None:
        return
    if size > MAX_FILE_BYTES:
        raise InputFileError(f"{file}: {size:,} bytes; a trajectory file has at most "
                             f"{MAX_POINTS:,} points and {MAX_FILE_BYTES:,} bytes")
    is_csv = file.suffix.lower() == ".csv"
    try:
        with file.open("rb") as handle:
            fits = (_lines_at_most(handle, MAX_POINTS + 1) if is_csv
                    else _brackets_at_most(handle, 2 * MAX_POINTS + 3))
    except OSError:
        return
    if not fits:
        counted = (f"more than {MAX_POINTS + 1:,} lines" if is_csv
                   else f"more than {2 * MAX_POINTS + 3:,} lists")
        raise InputFileError(f"{file}: {counted}; a trajectory file has at most "
                             f"{MAX_POINTS:,} points")


def load_trajectory(
    path: str | Path, speed_mm_s: float = DEFAULT_SPEED_MM_S, *, min_points: int = MIN_POINTS
) -> Trajectory:
    """Read platform poses from a CSV or JSON file.

    Parameters
    ----------
    path
        A ``.csv`` file whose header names its columns, in any order: ``x``,
        ``y``, ``z`` [mm], optionally ``rx``, ``ry``, ``rz`` (rotation vector
        [rad]) and ``t_s`` (arrival time [s]); or a ``.json`` file with the
        keys ``points`` (a list of [x, y, z] [mm]) and optional ``rotvecs``
        and ``t_s`` (a list of times [s]). Times are finite, the first >= 0,
        each at least :data:`~dualarm_opt.trajectory.bounds.MIN_TIME_STEP_S`
        after the one before, the last at most
        :data:`~dualarm_opt.trajectory.bounds.MAX_DURATION_S` after the first;
        with them, consecutive equal poses (a dwell) are allowed. Coordinates
        lie within :data:`~dualarm_opt.trajectory.bounds.MAX_COORDINATE_MM`,
        rotation-vector components within
        :data:`~dualarm_opt.trajectory.bounds.MAX_ROTATION_VECTOR_RAD`.
    speed_mm_s
        Path speed v [mm/s] of a file without times.
    min_points
        Fewest points the caller can use (for example 4 for a selection with
        forward differences); fewer is an error saying so.

    Raises
    ------
    ~dualarm_opt.exceptions.InputFileError
        On a missing or malformed file: an unknown, repeated or missing CSV
        column, or more than :data:`~dualarm_opt.trajectory.bounds.MAX_POINTS`
        points (counted before the file is parsed, :func:`check_file_size`).
    ~dualarm_opt.exceptions.InvalidInputError
        On bad values (NaN, infinity or a coordinate beyond its bound, wrong
        shape, repeated points without times, times that do not increase by
        the time resolution, too few points), naming the file and the line or key.
    """
    file = Path(path)
    suffix = file.suffix.lower()
    if suffix not in (".csv", ".json"):
        raise InputFileError(f"{file}: trajectory files must end in .csv or .json")
    check_file_size(file)
    points, rotvecs, times = _read_csv(file) if suffix == ".csv" else _read_json(file)
    _check_min_points(points.shape[0] if points.ndim else 0, min_points, str(file))
    _check_point_count(points.shape[0], str(file))
    try:
        return from_poses(points, rotvecs, speed_mm_s=speed_mm_s, times_s=times, name=file.stem)
    except InvalidInputError as exc:  # coinciding points, eq. (14)'s steps: name the file
        raise InvalidInputError(f"{file}: {exc}") from None
