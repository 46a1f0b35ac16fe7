"""Reading the user's input files (JSON, CSV and TOML) so that bad bytes give a clear error.

Every reader here raises :class:`~dualarm_opt.exceptions.InputFileError`
naming the file and the problem: a missing file, bytes that are not UTF-8, a
CSV field beyond the csv module's limit, JSON nested too deeply, numbers given
as strings or booleans, or integers too large for a float. A UTF-8 byte-order
mark, as some spreadsheet programs write, is accepted and ignored.
"""

from __future__ import annotations

import csv
import json
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np

from dualarm_opt.exceptions import DualArmOptError, InputFileError

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

#: Encoding of every input file; ``utf-8-sig`` drops a leading byte-order mark.
ENCODING = "utf-8-sig"


def read_text(path: str | Path, what: str) -> str:
    """The text of a UTF-8 file, or :class:`.InputFileError` naming ``what``."""
    file = Path(path)
    if file.is_dir():
        raise InputFileError(f"{what} file {file} is a folder; give the path of a file")
    if not file.is_file():
        raise InputFileError(f"{what} file not found: {file}")
    try:
        return file.read_text(encoding=ENCODING)
    except UnicodeDecodeError as exc:
        raise InputFileError(
            f"{what} file {file} is not UTF-8 text (byte {exc.start}: {exc.reason})"
        ) from None
    except OSError as exc:
        raise InputFileError(f"cannot read {what} file {file}: {exc.strerror}") from None


def read_toml(path: str | Path, what: str,
              error: type[DualArmOptError] = InputFileError) -> dict[str, Any]:
    """The table of a TOML file: :func:`read_text`'s errors, or ``error`` for invalid TOML."""
    file = Path(path)
    try:
        data: dict[str, Any] = tomllib.loads(read_text(file, what))
    except tomllib.TOMLDecodeError as exc:
        raise error(f"{file} is not valid TOML: {exc}") from None
    return data


def read_json(path: str | Path, what: str) -> Any:
    """Parse a JSON file; malformed, non-UTF-8 or absurdly nested input is an error."""
    text = read_text(path, what)
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputFileError(
            f"{what} file {path} is not valid JSON: {exc.msg} (line {exc.lineno}, "
            f"column {exc.colno})"
        ) from None
    except RecursionError:
        raise InputFileError(f"{what} file {path} is nested too deeply to be read") from None
    except ValueError as exc:  # for example an integer of more than 4300 digits
        raise InputFileError(f"{what} file {path}: {exc}") from None


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def number_array(value: Any, name: str, depth: int) -> np.ndarray[Any, np.dtype[np.float64]]:
    """Convert nested JSON lists of numbers (``depth`` levels) to a float array.

    Strings, booleans, ``null`` and integers too large for a float are
    rejected with :class:`~dualarm_opt.exceptions.InputFileError` naming ``name``; the shape is
    checked by the caller.
    """

    def check(item: Any, level: int) -> None:
        if level == depth:
            if not _is_number(item):
                raise InputFileError(f"{name} must hold numbers, found {json.dumps(item)[:40]}")
            try:
                finite = math.isfinite(float(item))
            except OverflowError:
                finite = False
            if not finite and isinstance(item, int):
                raise InputFileError(f"{name} holds a number too large for a float")
            return
        if not isinstance(item, list):
            raise InputFileError(
                f"{name} must be {'a list of ' * (depth - level)}numbers, "
                f"found {json.dumps(item)[:40]}"
            )
        for sub in item:
            check(sub, level + 1)

    check(value, 0)
    try:
        return np.array(value, dtype=float)
    except (OverflowError, ValueError) as exc:  # ragged lists
        raise InputFileError(f"{name} is not a regular array of numbers: {exc}") from None


def read_csv_rows(path: str | Path, what: str) -> tuple[list[str], list[tuple[int, list[str]]]]:
    """Header and data rows of a CSV file, each row with its 1-based line number.

    Blank lines are skipped. A row with more or fewer values than the header
    has columns is an error naming its line.
    """
    reader = csv.reader(read_text(path, what).splitlines())
    numbered: list[tuple[int, list[str]]] = []
    try:
        for row in reader:
            if row:
                numbered.append((reader.line_num, row))
    except csv.Error as exc:
        raise InputFileError(
            f"{what} file {path}, line {reader.line_num}: not readable as CSV ({exc})"
        ) from None
    if not numbered:
        raise InputFileError(f"{what} file {path} is empty")
    header = [name.strip() for name in numbered[0][1]]
    for line_no, row in numbered[1:]:
        if len(row) != len(header):
            raise InputFileError(
                f"{what} file {path}, line {line_no}: {len(row)} values, but the header has "
                f"{len(header)} columns"
            )
    return header, numbered[1:]


def read_csv_columns(path: str | Path, names: list[str],
                     what: str = "values") -> dict[str, np.ndarray[Any, np.dtype[np.float64]]]:
    """The columns ``names`` of a CSV file as finite floats, one value per data row.

    A missing column, a value that is not a finite number, or a file
    without data rows is an error naming the file, the line and the column.
    """
    header, rows = read_csv_rows(path, what)
    missing = [n for n in names if n not in header]
    if missing:
        raise InputFileError(f"{what} file {path}: no column {missing[0]!r} (the header has "
                             f"{', '.join(header[:8])}{' ...' if len(header) > 8 else ''})")
    if not rows:
        raise InputFileError(f"{what} file {path} has a header but no data rows")
    out = {}
    for name in names:
        column = header.index(name)
        values = []
        for line_no, row in rows:
            try:
                value = float(row[column])
            except ValueError:
                value = float("nan")
            if not np.isfinite(value):
                raise InputFileError(f"{what} file {path}, line {line_no}: {name} = "
                                     f"{row[column]!r} is not a finite number")
            values.append(value)
        out[name] = np.array(values)
    return out
