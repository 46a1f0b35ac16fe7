"""Closure ranks and motor validity of every robot of example-parallel-robots.

Usage: ``python benchmarks/reference_table.py [MIRROR]`` where MIRROR is a git
directory of https://github.com/Gepetto/example-parallel-robots (bare or not; default
``/work/.mirror/Gepetto+example-parallel-robots/repo``). Every folder under
``robots/`` of its HEAD holding both ``robot.urdf`` and ``robot.yaml`` is copied to a
temporary folder, loaded and assembled by the Pinocchio-only reference
(``tests/reference_closed_loop.py``), and its ranks at the closed configuration are
printed as a Markdown table. A robot that fails to load or to close gets a row
saying why.
"""

from __future__ import annotations

import dataclasses
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

import reference_closed_loop as ref  # noqa: E402

DEFAULT_MIRROR = Path("/work/.mirror/Gepetto+example-parallel-robots/repo")
NOTES: list[str] = []  # footnotes of the table
CLOSED = 1e-9  # a loop is closed below this residual (m, rad)
HEADER = (
    "robot",
    "joints (nv)",
    "loops",
    "closure rows",
    "closure rank (gap)",
    "mobility",
    "output frame",
    "output mobility (gap)",
    "idle",
    "designers' motors (count)",
    "valid all",
    "valid output",
    "closure residual after assembly",
)


def _git(mirror: Path, *args: str) -> bytes:
    return subprocess.run(["git", "-C", str(mirror), *args], check=True, capture_output=True).stdout


def _robot_folders(mirror: Path) -> tuple[list[str], list[str]]:
    """Folders with both files, and those with only some (relative to robots/)."""
    files = _git(mirror, "ls-tree", "-r", "--name-only", "HEAD", "robots").decode().split("\n")
    found: dict[str, set[str]] = {}
    for path in files:
        parts = path.split("/")
        if len(parts) >= 3 and parts[-1] in ("robot.urdf", "robot.yaml"):
            found.setdefault("/".join(parts[1:-1]), set()).add(parts[-1])
    # Other folders holding a URDF or YAML file of their own (a different layout).
    dirs = {
        "/".join(p.split("/")[1:-1])
        for p in files
        if p.count("/") >= 2 and p.endswith((".urdf", ".yaml"))
    }
    complete = sorted(d for d, names in found.items() if len(names) == 2)
    partial = sorted(
        d for d in dirs if d not in complete and not any(c.startswith(d + "/") for c in complete)
    )
    return complete, partial


def _gap(value: float | None) -> str:
    if value is None:
        return "-"
    return "inf" if value == float("inf") else f"{value:.1e}"


def _loops(robot: ref.PinocchioRobot) -> str:
    kinds = [kind for *_, kind in robot.loops]
    parts = [f"{kinds.count(k)}x{k}" for k in ("6d", "3d") if k in kinds]
    return f"{len(kinds)} ({' + '.join(parts)})" if kinds else "0"


def _valid_output(rep: ref.RankReport) -> str:
    if rep.valid_output is None:
        return "-"
    if rep.valid_output:
        return "yes"
    why = []
    if rep.motor_dofs != rep.output_mobility:
        why.append(f"{rep.motor_dofs} motors != {rep.output_mobility}")
    if rep.output_leak is not None and rep.output_leak > 1e-9:
        why.append(f"leak {rep.output_leak:.1e}")
    return f"no ({'; '.join(why)})"


def _row(mirror: Path, name: str, work: Path) -> list[str]:
    folder = work / name.replace("/", "__")
    folder.mkdir()
    for file in ("robot.urdf", "robot.yaml"):
        (folder / file).write_bytes(_git(mirror, "show", f"HEAD:robots/{name}/{file}"))
    try:
        robot = ref.load_pinocchio(folder)
    except Exception as exc:  # a row saying why
        return [name, *["-"] * (len(HEADER) - 2), f"load failed: {type(exc).__name__}: {exc}"]
    robot = dataclasses.replace(robot, name=name)
    label = name
    if robot.ignored_retypes:
        NOTES.append(
            f"{name}: joint_name entries not in the URDF, skipped as upstream "
            f"skips them: {', '.join(robot.ignored_retypes)}"
        )
        label += f" [{len(NOTES)}]"
    head = [label, str(robot.model.nv), _loops(robot)]
    try:
        q, residual = ref.closing_configuration(robot)
    except Exception as exc:
        return [*head, *["-"] * (len(HEADER) - 4), f"assembly raised {type(exc).__name__}: {exc}"]
    within = ref.within_limits(robot, q)
    if residual > CLOSED:
        return [*head, *["-"] * (len(HEADER) - 4), f"NOT CLOSED: {residual:.1e}"]
    rep = ref.ranks(robot, q)
    motors = str(len(robot.motors))
    if rep.motor_dofs != len(robot.motors):
        motors += f" ({rep.motor_dofs} dofs)"
    return [
        *head,
        str(rep.closure_rows),
        f"{rep.closure_rank} ({_gap(rep.closure_gap)})",
        str(rep.mobility),
        rep.output_frame or "none",
        "-" if rep.output_mobility is None else f"{rep.output_mobility} ({_gap(rep.output_gap)})",
        "-" if rep.idle is None else str(rep.idle),
        motors,
        "yes" if rep.valid_all else "no",
        _valid_output(rep),
        f"{residual:.1e}" + ("" if within else " (limits violated)"),
    ]


def main(argv: list[str]) -> int:
    mirror = Path(argv[0]) if argv else DEFAULT_MIRROR
    commit = _git(mirror, "rev-parse", "HEAD").decode().strip()
    complete, partial = _robot_folders(mirror)
    start = time.perf_counter()
    print(f"example-parallel-robots {commit}: ranks at the configuration assembled from the")
    print("URDF pose; gaps are the ratio of the last singular value counted nonzero to the")
    print(f"first counted zero (rtol 1e-9, dimensionless rows); closed below {CLOSED:g} (m, rad).")
    print()
    print("| " + " | ".join(HEADER) + " |")
    print("|" + "---|" * len(HEADER))
    with tempfile.TemporaryDirectory(prefix="reference-table-") as tmp:
        for name in complete:
            print("| " + " | ".join(_row(mirror, name, Path(tmp))) + " |", flush=True)
    for name in partial:
        note = "skipped: no robot.urdf + robot.yaml pair"
        print("| " + " | ".join([name, *["-"] * (len(HEADER) - 2), note]) + " |")
    print()
    for k, note in enumerate(NOTES, 1):
        print(f"[{k}] {note}")
    print(f"\n({time.perf_counter() - start:.1f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
