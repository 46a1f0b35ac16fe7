"""The paper study's outputs do not change: every CSV compared as data with a reference.

The reference CSVs in ``data/paper_reference/`` (gzip) are ``dualarm-opt paper``
with its defaults. The comparison does not depend on the CPU:

- the same files, the same columns, the same number of rows;
- text, booleans and integers exactly (scheme labels, ranks, ties, the Pareto
  set, the recommendation);
- the PSO joint paths (``*_joints_pso.csv``) bit for bit: they pass through no
  LAPACK routine and are the same on every x86 CPU checked (AMD EPYC, Intel
  Xeon, and OpenBLAS forced to the Haswell, Sandybridge and Prescott kernels);
- every other floating-point value within a relative 1e-9 of the larger of
  the two; a reference value of exactly 0 stays exactly 0. Values that are
  round-off rather than quantities (a pose residual of 1e-13 mm, a load of
  1e-12 N m on a joint the payload does not load) are compared against the
  scale of their column instead: within 1e-9 times the largest magnitude of
  the column; the residual columns (``*error*``, ``closure_*``, in mm or
  rad) within 1e-9 absolute, an exact 0 too (IPOPT ends 6e-14 mm from a
  target that Newton's iteration reaches exactly); and the IPOPT joint
  paths (``*_joints_ipopt.csv``) within 1e-12 rad (or mm) absolute, where a
  joint that the symmetric paths leave at 0 carries round-off of 1e-33 rad.

LAPACK's SVD and QR return different last bits on different CPUs, so the
conditioning values, singularity margins and loads move by about 1e-14
relative from one machine to the next; 1e-9 leaves five orders of margin
while any change of the method (a different pose, a different scheme) moves
them by far more. To record a new reference after a deliberate change::

    dualarm-opt paper --out /tmp/paper
    for f in /tmp/paper/*.csv; do
        gzip -n -9 -c "$f" > "tests/data/paper_reference/$(basename "$f").gz"
    done
"""

from __future__ import annotations

import csv
import gzip
import io
import math
import re
from pathlib import Path

from dualarm_opt.app.paper_run import PIPELINE_FILES, run_paper
from dualarm_opt.paper.published import PAPER_TABLE1

REFERENCE = Path(__file__).parent / "data" / "paper_reference"
RTOL = 1e-9
RESIDUAL_ATOL = 1e-9  # mm or rad
JOINT_ATOL = 1e-12  # rad or mm
_INTEGER = re.compile(r"^[+-]?\d+$")
_RESIDUAL = re.compile(r"error|^closure_")


def _rows(text: str) -> list[list[str]]:
    return list(csv.reader(io.StringIO(text)))


def _is_number(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return False
    return True


def _is_float_column(cells: list[str]) -> bool:
    """A column of numbers of which at least one is not an integer."""
    return all(map(_is_number, cells)) and any(not _INTEGER.match(c) for c in cells)


def _float_mismatch(ref: str, new: str, name: str, scale: float,
                    floor: float = 0.0) -> str | None:
    """Why ``new`` is not ``ref`` within the tolerance of its column, or None.

    ``floor``: an absolute tolerance of the whole file's columns (its joints').
    """
    a, b = float(ref), float(new)
    if a == b or (math.isnan(a) and math.isnan(b)):
        return None
    residual = _RESIDUAL.search(name) is not None
    if a == 0.0 and not (residual or floor):
        return "an exact zero moved"
    floor = max(floor, RESIDUAL_ATOL if residual else RTOL * scale)
    if math.isfinite(a) and math.isfinite(b) and abs(a - b) <= max(
            RTOL * max(abs(a), abs(b)), floor):
        return None
    return f"relative change {abs(a - b) / max(abs(a), abs(b)):.1e}"


def compare_csv(name: str, reference: str, written: str) -> list[str]:
    """Every difference between two CSV texts beyond the tolerances above, one line each."""
    ref, new = _rows(reference), _rows(written)
    if ref[0] != new[0]:
        return [f"{name}: columns {new[0]} instead of {ref[0]}"]
    if len(ref) != len(new):
        return [f"{name}: {len(new) - 1} rows instead of {len(ref) - 1}"]
    exact = name.endswith("_joints_pso.csv")
    floor = JOINT_ATOL if name.endswith("_joints_ipopt.csv") else 0.0
    problems = []
    for j, column in enumerate(ref[0]):
        cells = [row[j] for row in ref[1:]]
        numeric = not exact and _is_float_column(cells)
        scale = max((abs(float(c)) for c in cells if math.isfinite(float(c))),
                    default=0.0) if numeric else 0.0
        for i, (a, b) in enumerate(zip(cells, (row[j] for row in new[1:]), strict=True)):
            if a == b:
                continue
            why = _float_mismatch(a, b, column, scale, floor) if numeric and _is_number(b) \
                else "differs"
            if why:
                problems.append(f"{name} row {i + 1} ({ref[0][0]} {ref[i + 1][0]}) {column}: "
                                f"{a} -> {b} ({why})")
    return problems


def test_the_comparison_finds_a_moved_value_and_ignores_round_off() -> None:
    text = ("joints,peak_N_m,load_N_m,position_error_mm,rank\n"
            "1 2,500.0,1e-12,1e-13,1\n3 4,400.0,300.0,0,2\n5 6,1.0,0,0,3\n")
    assert compare_csv("x.csv", text, text.replace("500.0", "500.0000000000003")) == []
    assert compare_csv("x.csv", text, text.replace("1e-12", "3e-12")) == []  # round-off load
    assert compare_csv("x.csv", text, text.replace("1e-13", "4e-13")) == []  # residual, mm
    assert compare_csv("x.csv", text, text.replace("300.0,0,2", "300.0,6e-14,2")) == []
    assert compare_csv("x.csv", text, text.replace("300.0,0,2", "300.0,2e-9,2"))
    joints = "point,q1_rad,q7_rad\n0,1.5,1e-33\n1,1.25,-2e-34\n"
    assert compare_csv("z_joints_ipopt.csv", joints, joints.replace("1e-33", "-3e-34")) == []
    assert compare_csv("z_joints_ipopt.csv", joints, joints.replace("1e-33", "2e-12"))
    assert compare_csv("z_joints_ipopt.csv", joints, joints.replace("1.5,", "1.5000001,"))
    assert compare_csv("z_joints_other.csv", joints, joints.replace("1e-33", "-3e-34"))
    moved = compare_csv("x.csv", text, text.replace("500.0", "500.001"))
    assert len(moved) == 1 and "peak_N_m: 500.0 -> 500.001" in moved[0]
    assert compare_csv("x.csv", text, text.replace("1.0,0,0", "1.0,1e-20,0"))  # exact zero
    assert compare_csv("x.csv", text, text.replace(",1\n", ",2\n"))  # a rank
    assert compare_csv("x.csv", text, text.replace("400.0", "nan"))
    assert compare_csv("x.csv", text, text.replace("1 2", "1 3"))  # a label
    assert compare_csv("x_joints_pso.csv", text, text.replace("500.0", "500.0000000000003"))
    assert compare_csv("x.csv", text, text + "7 8,1,1,1,4\n")


def test_the_paper_command_writes_the_reference_csv_files_and_the_pipelines(tmp_path) -> None:
    """``paper`` through the study pipeline: the paper's CSVs unchanged, the pipeline's beside
    them, and the pipeline's Q (the tree's closed-loop path) the paper's IPOPT Q."""
    run = run_paper(tmp_path / "paper", workers=2)
    reference = {p.name.removesuffix(".gz"): p for p in REFERENCE.glob("*.csv.gz")}
    written = {p.name: p for p in run.paper.out_dir.glob("*.csv")}
    assert sorted(written) == sorted([*reference, "path.csv", "selection.csv"])
    assert {p.name for p in run.paper.out_dir.iterdir()} >= set(PIPELINE_FILES) - {
        "design.json"}  # the paper's spec optimises no geometry
    problems = [line for name in sorted(reference)
                for line in compare_csv(name, gzip.decompress(reference[name].read_bytes())
                                        .decode(), written[name].read_text())]
    assert not problems, f"{len(problems)} values moved:\n" + "\n".join(problems[:40])
    ipopt = list(csv.reader(io.StringIO(written["z0_joints_ipopt.csv"].read_text())))[1:]
    ours = list(csv.reader(io.StringIO(written["path.csv"].read_text())))[1:]
    assert len(ours) == len(ipopt)  # the tree's Newton path is IPOPT's on the limbs
    assert max(abs(float(a) - float(b)) for mine, theirs in zip(ours, ipopt, strict=True)
               for a, b in zip(mine[2:16], theirs[1:15], strict=True)) < 1e-12
    paper = {row["joints"]: row for row in csv.DictReader(
        io.StringIO(written["z0_selection.csv"].read_text()))}
    ranked = run.pipeline.ranking
    assert {" ".join(str(j + 1) for j in c.joints) for c in ranked} == set(paper)
    for c in ranked:
        expected = float(paper[" ".join(str(j + 1) for j in c.joints)]["Q_ipopt_rad2_s4"])
        assert math.isclose(c.q_index, expected, rel_tol=1e-8)
    marked = [c for c in ranked if c.designers]  # the paper's Table 1 choice for z0
    assert [tuple(j + 1 for j in c.joints) for c in marked] == [PAPER_TABLE1["z0"].joints]
    best = run.paper.selections["z0"].best_of("ipopt")
    assert tuple(j + 1 for j in run.pipeline.best.joints) in {s.joints for s in best}
    report = (run.paper.out_dir / "report.md").read_text()
    assert "## The study pipeline on the paper's robot" in report and "robot.png" in report
