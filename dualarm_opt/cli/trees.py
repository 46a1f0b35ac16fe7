"""The commands on a tree with loop closures: ``schemes``, ``home``, ``ik``, ``select``, ``fk``.

:mod:`~dualarm_opt.cli.main` hands a command here when its ``--mechanism``
names a tree (:func:`~dualarm_opt.mechanism.tree.tree_file.is_tree_spec`).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from dualarm_opt.app.tree_run import (
    TreeFkOptions,
    TreeMotionOptions,
    TreeSelectOptions,
    run_tree_fk,
    run_tree_home,
    run_tree_ik,
    run_tree_schemes,
    run_tree_select,
)
from dualarm_opt.arguments import CliError, tree_options
from dualarm_opt.mechanism.tree import is_tree_spec
from dualarm_opt.outputs import check_output_file, csv_text, write_atomic
from dualarm_opt.report.tree import (
    assembly_json,
    assembly_text,
    fk_json,
    fk_rows,
    fk_text,
    output_path_json,
    output_path_rows,
    output_path_text,
    tree_schemes_json,
    tree_schemes_text,
    tree_selection_json,
    tree_selection_text,
)


def _need_trajectory(args: argparse.Namespace) -> None:
    if args.trajectory is None:
        raise CliError("--trajectory is needed for a tree: line:DX,DY,DZ[,N], "
                       "arc:OX,OY,OZ,DEG[,AX,AY,AZ[,N]], a named trajectory or a file of poses")


def tree_schemes(args: argparse.Namespace) -> int:
    """``schemes`` on a tree: mobility, output mobility, the best schemes, the designers'."""
    run = run_tree_schemes(args.mechanism, tree_options(args))
    parts = (run.tree, run.assembly, run.schemes)
    print(json.dumps(tree_schemes_json(*parts), indent=2) if args.json
          else "\n".join(tree_schemes_text(*parts)))
    return 0


def tree_home(args: argparse.Namespace, out: Path | None) -> int:
    """``home`` on a tree: the assembly from the file's pose."""
    run = run_tree_home(args.mechanism, tree_options(args))
    lines = assembly_text(run.tree, run.assembly)
    if out is not None:
        write_atomic(out, json.dumps({"q": run.assembly.configuration.tolist()}, indent=2) + "\n")
        lines.append(f"configuration written to {out}")
    print(json.dumps(assembly_json(run.tree, run.assembly), indent=2) if args.json
          else "\n".join(lines))
    return 0


def tree_ik(args: argparse.Namespace) -> int:
    """``ik`` on a tree: the output path from the assembly, every joint at every point."""
    _need_trajectory(args)
    out = check_output_file(args.out, force=args.force) if args.out is not None else None
    options = TreeMotionOptions(tree_options(args), args.trajectory, args.task, args.solver)
    run = run_tree_ik(args.mechanism, options)
    if out is not None:
        write_atomic(out, csv_text(output_path_rows(run.tree, run.path, run.solution)))
    print(json.dumps(output_path_json(run.tree, run.path, run.solution), indent=2) if args.json
          else "\n".join(output_path_text(run.tree, run.path, run.solution, out)))
    return 0


def tree_select(args: argparse.Namespace) -> int:
    """``select`` on a tree: the best valid schemes and the designers' ranked along a path."""
    _need_trajectory(args)
    motion = TreeMotionOptions(tree_options(args), args.trajectory, args.task, "exact")
    run = run_tree_select(args.mechanism, TreeSelectOptions(
        motion, candidates=args.top or 10, payload_kg=args.payload_kg or 0.0))
    print(json.dumps(tree_selection_json(run.tree, run.mode, run.ranking), indent=2)
          if args.json else "\n".join(tree_selection_text(run.tree, run.mode, run.ranking)))
    return 0


def fk(args: argparse.Namespace) -> int:
    """``fk``: where a tree is when a scheme's motors take given values."""
    if not is_tree_spec(args.mechanism):
        raise CliError(f"--mechanism {args.mechanism}: fk takes a tree with loop closures (a robot "
                       "folder or a tree file)")
    out = check_output_file(args.out, force=args.force) if args.out is not None else None
    if (args.actuated is None) == (args.actuated_csv is None):
        raise CliError("give the motors' values with --actuated V,V,... or --actuated-csv FILE")
    run = run_tree_fk(args.mechanism, TreeFkOptions(tree_options(args), args.scheme,
                                                    args.actuated, args.actuated_csv))
    if out is not None:
        write_atomic(out, csv_text(fk_rows(run.tree, run.result)))
    print(json.dumps(fk_json(run.tree, run.actuated, run.result), indent=2) if args.json
          else "\n".join(fk_text(run.tree, run.actuated, run.result, out)))
    return 0
