"""Command-line interface ``dualarm-opt``: the parser's commands run, their outputs printed.

Bad input ends with one line on stderr and exit code 2; a failed computation
(an unreachable trajectory point) with one line and exit code 1; Ctrl-C with
130 and SIGTERM with 143, at any moment, with every earlier output as it was
(:mod:`dualarm_opt.interrupts` records the signal, so a library that catches
the exception does not hide it); a closed pipe (``dualarm-opt ... | head -1``)
quietly with 141. Never a traceback.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import signal
import sys
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from tqdm import tqdm

from dualarm_opt.app.dynamics_run import DynamicsOptions, dynamics_schemes, run_dynamics
from dualarm_opt.app.home_run import run_home
from dualarm_opt.app.ik_run import IkOptions, run_ik
from dualarm_opt.app.schemes_run import SchemesOptions, run_schemes
from dualarm_opt.app.select_run import SelectOptions, run_select
from dualarm_opt.app.solve_rate_run import SolveRateOptions, run_solve_rate
from dualarm_opt.app.statics_run import run_statics
from dualarm_opt.app.study import open_study
from dualarm_opt.arguments import (
    CliError,
    build_parser,
    check_limb_options,
    motors_of,
    name_list,
    payload_of,
    pso_options,
    scheme_joints,
    weights_of,
)
from dualarm_opt.cli.drawing import draw, study
from dualarm_opt.cli.progress import progress_bar
from dualarm_opt.cli.trees import fk, tree_home, tree_ik, tree_schemes, tree_select
from dualarm_opt.exceptions import (
    DesignInfeasibleError,
    DualArmOptError,
    ForwardKinematicsError,
    IKFailedError,
)
from dualarm_opt.interrupts import EXIT_CODES, PROG, Terminated, check, handling_signals, say
from dualarm_opt.mechanism import Mechanism
from dualarm_opt.mechanism.tree import is_tree_spec
from dualarm_opt.outputs import (
    ResultFolder,
    check_output_file,
    csv_text,
    write_all_atomic,
    write_atomic,
)
from dualarm_opt.physics.actuator_kinds import scheme_kinds
from dualarm_opt.physics.dynamics import check_regular, path_rates
from dualarm_opt.report.dynamics import (
    MAX_REPORTED_SCHEMES,
    dynamics_json,
    dynamics_rows,
    dynamics_text,
    singularity_warning,
)
from dualarm_opt.report.home import home_text
from dualarm_opt.report.ik import ik_rows, ik_summary, ik_text
from dualarm_opt.report.schemes import (
    LISTED_SCHEMES,
    enumeration_json,
    enumeration_summary,
    ranked_json,
    ranked_text,
    sensitivity_warning,
)
from dualarm_opt.report.selection import selection_json, selection_text
from dualarm_opt.report.solve_rate import solve_rate_text
from dualarm_opt.report.statics import statics_report_json, statics_text
from dualarm_opt.schemes import InputScheme, passive_count

#: Exit code of a run whose reader closed the pipe (besides 0, 1, 2 and the signals' codes).
EXIT_BROKEN_PIPE = 141

#: The option of the command line that sets each library parameter an error may name
#: (:attr:`~dualarm_opt.exceptions.DualArmOptError.parameter`).
OPTIONS = {"duration_s": "--duration-s", "force": "--force", "out": "--out",
           "payload": "--payload-kg", "resume": "--resume", "trajectory": "--trajectory"}


def option_message(error: DualArmOptError) -> str:
    """The message of ``error``, the parameter it names written as the command line's option.

    A library message names a parameter as what to pass (``force=True``,
    ``trajectory=...``) or, first, as the value at fault (``duration_s: ...``;
    :mod:`dualarm_opt.exceptions`); an error of another parameter, or of none,
    is left as it is.
    """
    message = str(error)
    option = OPTIONS.get(error.parameter or "")
    if option is None:
        return message
    name = re.escape(str(error.parameter))
    message = re.sub(rf"(?<![\w.]){name}=(?:True|\.\.\.)", option, message)
    return re.sub(rf"^{name}:", f"{option}:", message)


def _cmd_schemes(args: argparse.Namespace) -> int:
    if is_tree_spec(args.mechanism):
        return tree_schemes(args)
    check_limb_options(args)
    study = open_study(args.mechanism, progress_bar)
    run = run_schemes(study, SchemesOptions(configuration=args.configuration, top=args.top,
                                            min_score=args.min_score, per_limb=args.per_limb))
    if run.enumeration is None and run.ranked is not None and run.count is not None:
        parts = (study.mechanism, run.ranked, run.count)
        print(json.dumps(ranked_json(*parts), indent=2) if args.json else ranked_text(*parts))
        return 0
    assert run.enumeration is not None
    warning = sensitivity_warning(run.enumeration)
    if warning is not None:
        warnings.warn(warning, UserWarning, stacklevel=1)
    if args.json:
        print(json.dumps(enumeration_json(study.mechanism, run.enumeration), indent=2))
    else:
        print(enumeration_summary(run.enumeration, published=run.published,
                                  rank=passive_count(study.mechanism),
                                  limit=None if args.all else LISTED_SCHEMES, top=args.top))
    return 0


def _cmd_ik(args: argparse.Namespace) -> int:
    if is_tree_spec(args.mechanism):
        return tree_ik(args)
    check_limb_options(args)
    out = check_output_file(args.out, force=args.force) if args.out is not None else None
    study = open_study(args.mechanism, progress_bar)
    options = IkOptions(trajectory=args.trajectory, duration_s=args.duration_s,
                        solver=args.solver, seed=args.seed)
    result = run_ik(study, options, progress_bar)
    summary = ik_summary(result)
    if out is not None:
        write_atomic(out, csv_text(ik_rows(study.mechanism, result, args.errors)))
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print("\n".join(ik_text(summary)))
        if out is not None:
            print(f"joint angles{' and errors' if args.errors else ''} written to {out}")
    return 0


def _check_reported(args: argparse.Namespace, mechanism: Mechanism,
                    schemes: Sequence[InputScheme]) -> None:
    """At most one report's schemes; ``--out`` and ``--plot`` need one (before any work).

    More candidates than :data:`~dualarm_opt.report.dynamics.MAX_REPORTED_SCHEMES`
    are refused (the Stewart platform's 44,868): ``--scheme`` gives one, and
    ``select`` ranks them all by a dynamic criterion.
    """
    if len(schemes) > MAX_REPORTED_SCHEMES:
        criteria = ",".join(f"dyn_peak_{'force' if kind == 'prismatic' else 'torque'}"
                            for kind in sorted(scheme_kinds(mechanism.joint_units, schemes),
                                               reverse=True))
        raise CliError(
            f"{mechanism.name} has {len(schemes):,} candidate schemes, more than the "
            f"{MAX_REPORTED_SCHEMES:,} one dynamics report lists: give one with --scheme "
            "\"J1 J2 ...\", or rank them all by their forces with 'dualarm-opt select "
            f"--mechanism {args.mechanism} --solvers exact --criteria {criteria}'")
    for option in ("out", "plot"):
        if getattr(args, option) is not None and len(schemes) > 1:
            raise CliError(f"--{option} writes one scheme: give --scheme (there are "
                           f"{len(schemes)} candidates)")


def _dynamics_files(args: argparse.Namespace) -> tuple[Path | None, Path | None]:
    """``--out`` and ``--plot``, checked before any work: two different files, a PNG plot."""
    out = check_output_file(args.out, force=args.force) if args.out is not None else None
    plot = check_output_file(args.plot, force=args.force) if args.plot is not None else None
    if plot is not None and plot.suffix.lower() != ".png":
        raise CliError(f"--plot writes a PNG image; give a file name ending in .png, not {plot}")
    if out is not None and plot is not None and out.resolve() == plot.resolve():
        raise CliError(f"--out and --plot name the same file, {out}; give two files")
    return out, plot


def _cmd_dynamics(args: argparse.Namespace) -> int:
    out, plot = _dynamics_files(args)
    study = open_study(args.mechanism, progress_bar)
    mechanism = study.mechanism
    joints = scheme_joints(args, mechanism)
    schemes = dynamics_schemes(study, joints)
    _check_reported(args, mechanism, schemes)
    options = DynamicsOptions(trajectory=args.trajectory, duration_s=args.duration_s,
                              solver=args.solver, payload=payload_of(args),
                              motors=motors_of(args))  # the loads checked before any work
    run = run_dynamics(study, schemes, options, progress_bar)
    if joints is not None:
        check_regular(run.results[0])  # a singular scheme: one line, exit 2, nothing written
    warning = singularity_warning(run.results)
    if warning is not None:
        warnings.warn(warning, UserWarning, stacklevel=1)
    files: dict[Path, str | bytes] = {}  # written together: both files or neither
    if out is not None:
        q = run.ik.q
        files[out] = csv_text(dynamics_rows(run.results[0], q,
                                            *path_rates(q, run.ik.trajectory.times_s)))
    if plot is not None:
        from dualarm_opt.figures.dynamics import plot_torque_speed, png_bytes  # matplotlib

        files[plot] = png_bytes(plot_torque_speed(mechanism, run.results[0]))
    write_all_atomic(files)
    name = run.ik.trajectory.name
    print(json.dumps(dynamics_json(mechanism, name, args.solver, run.results), indent=2)
          if args.json else dynamics_text(mechanism, name, args.solver, run.results))
    return 0


def _cmd_solve_rate(args: argparse.Namespace) -> int:
    out = check_output_file(args.out, force=args.force) if args.out is not None else None
    study = open_study(args.mechanism, progress_bar)
    options = SolveRateOptions(limb=args.limb, solver=args.solver, n=args.n, seed=args.seed,
                               budget_ms=args.budget_ms)
    result = run_solve_rate(study, options, progress_bar)
    if out is not None:
        write_atomic(out, csv_text(result.rows()))
    summary = result.summary()
    print(json.dumps(summary, indent=2) if args.json else "\n".join(solve_rate_text(summary)))
    return 0


def _cmd_select(args: argparse.Namespace) -> int:
    if is_tree_spec(args.mechanism):
        return tree_select(args)
    check_limb_options(args)
    options = SelectOptions(
        trajectory=args.trajectory, duration_s=args.duration_s,
        solvers=name_list(args.solvers, "--solvers"),
        seeds=tuple(range(args.seed, args.seed + args.seeds)),
        criteria=name_list(args.criteria, "--criteria"), payload=payload_of(args),
        motors=motors_of(args), weights=weights_of(args.weights) if args.weights else None,
        solver_options=pso_options(args), workers=args.workers)
    study = open_study(args.mechanism, progress_bar)
    result = run_select(study, options, progress_bar)
    print(json.dumps(selection_json(result, study.mechanism), indent=2) if args.json
          else selection_text(result, args.top))
    return 0


def _cmd_statics(args: argparse.Namespace) -> int:
    payload = payload_of(args)
    if payload is None:
        raise CliError("statics needs --payload-kg")
    study = open_study(args.mechanism, progress_bar)
    run, mechanism = run_statics(study, payload, args.configuration), study.mechanism
    print(json.dumps(statics_report_json(mechanism, run.where, run.q, run.centre_mm, payload,
                                         run.statics), indent=2)
          if args.json else statics_text(mechanism, run.where, run.centre_mm, payload,
                                         run.schemes, run.statics, args.top))
    return 0


def _cmd_home(args: argparse.Namespace) -> int:
    out = check_output_file(args.out, force=args.force) if args.out is not None else None
    if is_tree_spec(args.mechanism):
        return tree_home(args, out)
    check_limb_options(args)
    run = run_home(args.mechanism, seed=args.seed, progress=progress_bar)
    q, lines, data = run.result.q, home_text(run.mechanism, run.result), run.result.as_json()
    if out is not None:
        write_atomic(out, json.dumps({"q": q.tolist()}, indent=2) + "\n")
        lines.append(f"configuration written to {out}")
    print(json.dumps(data, indent=2) if args.json else "\n".join(lines))
    return 0


def _cmd_sweep(args: argparse.Namespace) -> int:
    from dualarm_opt.report.sweep import sweep_text
    from dualarm_opt.sweep import run_sweep

    bar: dict[str, Any] = {}
    failures = 0

    def start(n_tasks: int, n_todo: int) -> None:
        bar["bar"] = tqdm(total=n_tasks, initial=n_tasks - n_todo, desc="sweep", unit="task",
                          file=sys.stderr, disable=None)

    def step(result: Any) -> None:
        nonlocal failures
        failures += result.status != "ok"
        bar["bar"].set_postfix(failed=failures, refresh=False)
        bar["bar"].update(1)

    try:
        result = run_sweep(args.spec, args.out, scheduler=args.scheduler, workers=args.workers,
                           resume=args.resume, progress=step, on_start=start)
    finally:
        if "bar" in bar:
            bar["bar"].close()
    print("\n".join(sweep_text(result)))
    return 0


def _cmd_design(args: argparse.Namespace) -> int:
    from dualarm_opt.app.design_run import run_design
    from dualarm_opt.design.spec import DesignSpecError, load_design_spec
    from dualarm_opt.report.design import design_text, write_design

    spec = load_design_spec(args.spec)
    if args.grid is not None and len(spec.parameters) < 2:
        raise DesignSpecError(f"--grid needs two design parameters; {args.spec} has one")
    files = ["design.json", "paths.csv", *(["grid.csv", "grid.png"] if args.grid else [])]
    folder = ResultFolder(args.out, files)
    run = run_design(spec, grid=args.grid, workers=args.workers, progress=progress_bar)
    with folder:
        write_design(folder, run.mechanism, spec, run.result, run.grid, run.ranked,
                     run.grid_defaults)
    print("\n".join(design_text(run.result, run.grid)))
    print(f"results written to {folder.out}")
    return 0


def _cmd_examples(args: argparse.Namespace) -> int:
    from dualarm_opt.examples import EXAMPLE_FILES, copy_examples

    paths = copy_examples(args.out, force=args.force)
    width = max(len(p.name) for p in paths)
    print(f"copied {len(paths)} examples into {args.out}:")
    print("\n".join(f"  {p.name:<{width}}  {EXAMPLE_FILES[p.name]}" for p in paths))
    print(f"try: dualarm-opt schemes --mechanism {Path(args.out) / 'dual_panda.toml'} --top 5")
    return 0


def _cmd_cache(args: argparse.Namespace) -> int:
    from dualarm_opt.compiled import cache_summary, clear_cache
    from dualarm_opt.report.cache import cache_json, cache_text

    removed = clear_cache() if args.clear else None
    summary = cache_summary()
    print(json.dumps(cache_json(summary, removed), indent=2) if args.json
          else "\n".join(cache_text(summary, removed)))
    return 0


def _cmd_paper(args: argparse.Namespace) -> int:
    # The study draws figures: matplotlib is imported only for this command.
    from dualarm_opt.app.paper_run import paper_run_text, run_paper

    run = run_paper(args.out, seeds=tuple(range(args.seed, args.seed + args.seeds)),
                    solver_options=pso_options(args), workers=args.workers,
                    progress=progress_bar)
    print("\n".join(paper_run_text(run)))
    return 0


#: Each command's function, by the name ``build_parser`` gives it.
COMMANDS: dict[str, Callable[[argparse.Namespace], int]] = {
    "schemes": _cmd_schemes, "ik": _cmd_ik, "fk": fk, "draw": draw, "study": study,
    "dynamics": _cmd_dynamics,
    "solve-rate": _cmd_solve_rate,
    "select": _cmd_select, "statics": _cmd_statics, "home": _cmd_home, "sweep": _cmd_sweep,
    "design": _cmd_design, "examples": _cmd_examples, "cache": _cmd_cache, "paper": _cmd_paper,
}


def _show_warning(message: Warning | str, category: type[Warning], filename: str, lineno: int,
                  file: Any = None, line: str | None = None) -> None:
    """A warning as one line on stderr, like the errors (``warnings.showwarning``)."""
    print(f"{PROG}: warning: {message}", file=sys.stderr)


def _run(parser: argparse.ArgumentParser, argv: Sequence[str] | None) -> int:
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 0
    try:
        try:
            with warnings.catch_warnings():
                warnings.showwarning = _show_warning
                code = COMMANDS[args.command](args)
        except Exception:
            check()  # an error that a signal caused (Dask stopped while it started, say)
            raise
        check()  # a signal that a library caught ends the run before it reports success
        return code
    except (IKFailedError, DesignInfeasibleError, ForwardKinematicsError) as exc:
        print(f"{PROG}: error: {option_message(exc)}", file=sys.stderr)
        return 1
    except DualArmOptError as exc:
        print(f"{PROG}: error: {option_message(exc)}", file=sys.stderr)
        return 2


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; return the exit code (0 success, 1 failure, 2 bad input, see module)."""
    try:
        with handling_signals():
            code = _run(build_parser(), argv)
            sys.stdout.flush()  # a closed pipe shows here, not at interpreter exit
            return code
    except (KeyboardInterrupt, Terminated) as exc:
        signum = signal.SIGINT if isinstance(exc, KeyboardInterrupt) else signal.SIGTERM
        say(signum)
        return EXIT_CODES[signum]
    except BrokenPipeError:
        # The reader went away (``| head``): send the rest of stdout nowhere, quietly.
        try:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
        except (OSError, ValueError):  # stdout is not a file (for example in tests)
            pass
        return EXIT_BROKEN_PIPE
