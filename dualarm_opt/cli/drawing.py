"""The ``draw`` command: the robot's picture, and its motion along a path."""

from __future__ import annotations

import argparse
from pathlib import Path

from dualarm_opt.app.draw_run import DrawOptions, DrawRun, run_draw
from dualarm_opt.arguments import CliError, check_limb_options, tree_options
from dualarm_opt.cli.progress import progress_bar
from dualarm_opt.mechanism.tree import is_tree_spec
from dualarm_opt.outputs import ResultFolder, check_output_file, write_all_atomic, write_atomic


def draw(args: argparse.Namespace) -> int:
    """``draw``: the robot with its motors marked; with ``--trajectory`` a strip and a GIF."""
    if not is_tree_spec(args.mechanism):
        check_limb_options(args)
    if (args.strip or args.gif) and args.trajectory is None:
        raise CliError("--strip and --gif draw the robot along --trajectory, which is missing")
    targets = [Path(p) for p in (args.out, args.strip, args.gif) if p is not None]
    for path in targets:
        check_output_file(path, force=args.force)
    run = run_draw(args.mechanism, DrawOptions(tree_options(args), args.scheme,
                                               args.trajectory, args.meshes))
    from dualarm_opt.figures.dynamics import png_bytes  # matplotlib: only drawing needs it
    from dualarm_opt.figures.robot import motion_gif, plot_motion, plot_robot

    files: dict[Path, str | bytes] = {Path(args.out): png_bytes(plot_robot(run.drawing, run.name))}
    if args.strip is not None:
        files[Path(args.strip)] = png_bytes(plot_motion(run.path, run.margins, run.name,
                                                        args.frames))
    if args.gif is not None:
        files[Path(args.gif)] = motion_gif(run.path, run.margins, run.name)
    write_all_atomic(files)
    print(f"{run.name}: drawn to {', '.join(str(p) for p in files)}"
          + (f" ({len(run.path)} poses, smallest margin {min(run.margins):.3f})"
             if run.path else "") + _meshes_text(run))
    return 0


def _meshes_text(run: DrawRun) -> str:
    """What the picture shows of the URDF's visual meshes."""
    if run.visuals is None or not (run.visuals.meshes or run.visuals.missing):
        return ""
    missing = run.visuals.missing
    return (f"; {len(run.visuals.meshes)} visual meshes drawn"
            + (f", {len(missing)} not found or unreadable (first: {missing[0]})"
               if missing else ""))


def study(args: argparse.Namespace) -> int:
    """``study``: every step of a user's study, its folder written at once at the end."""
    from dualarm_opt.app.mechanism_study import load_study_spec, run_mechanism_study
    from dualarm_opt.app.study_report import STUDY_FILES, study_files

    spec = load_study_spec(args.spec)
    folder = ResultFolder(args.out, STUDY_FILES)  # checked before any work
    result = run_mechanism_study(spec, progress=progress_bar)
    with progress_bar(1, "pictures", "set") as step:
        files = study_files(result)
        step(0)
    with folder:
        for name, data in files.items():
            write_atomic(folder.path(name), data)
    print(f"{result.tree.name}: recommended motors "
          f"{', '.join(result.tree.joint_names[j] for j in result.best.joints)}; "
          f"{len(files)} files written to {folder.out}")
    return 0
