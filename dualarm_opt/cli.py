"""Command-line interface ``dualarm-opt``.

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
import signal
import sys
import warnings
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any

from tqdm import tqdm

from dualarm_opt.app.study import Study, open_study
from dualarm_opt.arguments import (
    CliError,
    build_parser,
    motors_of,
    name_list,
    payload_of,
    pso_options,
    weights_of,
)
from dualarm_opt.configurations import schemes_configuration, statics_configuration
from dualarm_opt.exceptions import DesignInfeasibleError, DualArmOptError, IKFailedError
from dualarm_opt.home import find_home, home_platform_pose
from dualarm_opt.interrupts import EXIT_CODES, PROG, Terminated, check, handling_signals, say
from dualarm_opt.mechanism import get_mechanism
from dualarm_opt.mechanism.builtins import PublishedCounts
from dualarm_opt.mechanism.parameters import build_mechanism
from dualarm_opt.outputs import (
    ResultFolder,
    check_output_file,
    csv_text,
    write_all_atomic,
    write_atomic,
)
from dualarm_opt.physics.dynamics import ChainDynamics, check_regular, path_rates
from dualarm_opt.physics.motion import DIFFERENCES
from dualarm_opt.physics.statics import scheme_statics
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
    sensitivity_warning,
)
from dualarm_opt.report.selection import selection_json, selection_text
from dualarm_opt.report.solve_rate import solve_rate_text
from dualarm_opt.report.statics import statics_report_json, statics_text
from dualarm_opt.schemes import InputScheme, enumerate_schemes, passive_count, scheme_for
from dualarm_opt.selection import (
    check_candidates,
    check_criteria,
    check_solver_names,
    select_scheme,
)
from dualarm_opt.solvers import is_stochastic, make_solver, solve_trajectory
from dualarm_opt.solvers.registry import solver_option_names
from dualarm_opt.solvers.solve_rate import limb_index, measure_solve_rate

if TYPE_CHECKING:  # the design modules are imported by the design command only
    from dualarm_opt.design import CandidateDesign, DesignResult
    from dualarm_opt.design.grid import GridResult
    from dualarm_opt.design.spec import DesignSpec

#: Exit code of a run whose reader closed the pipe (besides 0, 1, 2 and the signals' codes).
EXIT_BROKEN_PIPE = 141


def _published(args: argparse.Namespace, study: Study) -> PublishedCounts | None:
    """The counts the built-in's source publishes, when the run is the published one.

    That is the built-in at its reference configuration and default split.
    """
    default_run = (args.configuration in (None, study.defaults.reference_configuration)
                   and args.per_limb is None)
    return study.published if default_run else None


def _cmd_schemes(args: argparse.Namespace) -> int:
    study = open_study(args.mechanism, progress_bar)
    mechanism, defaults = study.mechanism, study.defaults
    result = enumerate_schemes(
        mechanism, schemes_configuration(mechanism, args.configuration, defaults),
        min_score=defaults.min_score if args.min_score is None else args.min_score,
        per_limb=defaults.per_limb if args.per_limb is None else args.per_limb,
    )
    warning = sensitivity_warning(result)
    if warning is not None:
        warnings.warn(warning, UserWarning, stacklevel=1)
    if args.json:
        print(json.dumps(enumeration_json(mechanism, result), indent=2))
    else:
        print(enumeration_summary(result, published=_published(args, study),
                                  rank=passive_count(mechanism),
                                  limit=None if args.all else LISTED_SCHEMES, top=args.top))
    return 0


@contextmanager
def progress_bar(total: int | None, description: str,
                 unit: str = "pt") -> Iterator[Callable[[int], None]]:
    """A tqdm progress bar on stderr (hidden when stderr is not a terminal).

    Each step is a checkpoint for a Ctrl-C that a solver swallowed.
    """
    with tqdm(total=total, desc=description, unit=unit, file=sys.stderr, disable=None,
              leave=False) as bar:

        def step(_index: int) -> None:
            check()
            bar.update(1)

        yield step


def _cmd_ik(args: argparse.Namespace) -> int:
    out = check_output_file(args.out, force=args.force) if args.out is not None else None
    study = open_study(args.mechanism, progress_bar)
    mechanism = study.mechanism
    trajectory = study.trajectory(args.trajectory, duration_s=args.duration_s)
    with progress_bar(trajectory.n_points, f"{args.solver} {trajectory.name}") as step:
        result = solve_trajectory(study.limb_solvers(args.solver), trajectory,
                                  seed=args.seed, progress=step)
    summary = ik_summary(result)
    if out is not None:
        write_atomic(out, csv_text(ik_rows(mechanism, result, args.errors)))
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print("\n".join(ik_text(summary)))
        if out is not None:
            print(f"joint angles{' and errors' if args.errors else ''} written to {out}")
    return 0


def _dynamics_schemes(args: argparse.Namespace, study: Study) -> tuple[InputScheme, ...]:
    """``--scheme``'s scheme, or every candidate; ``--out`` and ``--plot`` need one scheme.

    More candidates than :data:`~dualarm_opt.report.dynamics.MAX_REPORTED_SCHEMES`
    are refused before any work (the Stewart platform's 44,868): ``--scheme``
    gives one, and ``select`` ranks them all by a dynamic criterion.
    """
    mechanism = study.mechanism
    if args.scheme is not None:
        needed = (f"the {mechanism.n_joints - passive_count(mechanism)} actuated joint numbers "
                  f"of one scheme (1-{mechanism.n_joints}, separated by spaces or commas)")
        try:
            joints = [int(j) for j in args.scheme.replace(",", " ").split()]
        except ValueError:
            raise CliError(f"--scheme needs {needed}; got {args.scheme!r}") from None
        if not joints:
            raise CliError(f"--scheme is empty: it needs {needed}")
        return (check_candidates([scheme_for(mechanism, joints)], mechanism)[0],)
    schemes = study.candidates()
    if len(schemes) > MAX_REPORTED_SCHEMES:
        raise CliError(
            f"{mechanism.name} has {len(schemes):,} candidate schemes, more than the "
            f"{MAX_REPORTED_SCHEMES:,} one dynamics report lists: give one with --scheme "
            "\"J1 J2 ...\", or rank them all by their forces with 'dualarm-opt select "
            f"--mechanism {args.mechanism} --solvers exact --criteria dyn_peak_torque'")
    for option in ("out", "plot"):
        if getattr(args, option) is not None and len(schemes) > 1:
            raise CliError(f"--{option} writes one scheme: give --scheme (there are "
                           f"{len(schemes)} candidates)")
    return schemes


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
    schemes = _dynamics_schemes(args, study)
    payload, motors = payload_of(args), motors_of(args)  # checked before any work
    trajectory = study.trajectory(args.trajectory, 4, duration_s=args.duration_s)
    with progress_bar(trajectory.n_points, f"{args.solver} {trajectory.name}") as step:
        ik = solve_trajectory(study.limb_solvers(args.solver), trajectory, progress=step)
    results = ChainDynamics(mechanism).scheme_dynamics(
        schemes, ik.q, trajectory.times_s, payload, motors)
    if args.scheme is not None:
        check_regular(results[0])  # a singular scheme: one line, exit 2, nothing written
    warning = singularity_warning(results)
    if warning is not None:
        warnings.warn(warning, UserWarning, stacklevel=1)
    files: dict[Path, str | bytes] = {}  # written together: both files or neither
    if out is not None:
        qd, qdd = path_rates(ik.q, trajectory.times_s)
        files[out] = csv_text(dynamics_rows(results[0], ik.q, qd, qdd))
    if plot is not None:
        from dualarm_opt.figures.dynamics import plot_torque_speed, png_bytes  # matplotlib

        files[plot] = png_bytes(plot_torque_speed(mechanism, results[0]))
    write_all_atomic(files)
    print(json.dumps(dynamics_json(mechanism, trajectory.name, args.solver, results), indent=2)
          if args.json else dynamics_text(mechanism, trajectory.name, args.solver, results))
    return 0


def _runs(solvers: Sequence[str], seeds: int) -> int:
    return sum(seeds if is_stochastic(name) else 1 for name in solvers)


def _cmd_solve_rate(args: argparse.Namespace) -> int:
    out = check_output_file(args.out, force=args.force) if args.out is not None else None
    mechanism = open_study(args.mechanism, progress_bar).mechanism
    limb_index(mechanism, args.limb)  # an unknown limb fails before anything is built
    options = ({"budget_ms": args.budget_ms} if "budget_ms" in solver_option_names(args.solver)
               else {})
    with progress_bar(args.n, f"{args.solver} solve rate") as step:
        result = measure_solve_rate(
            mechanism, lambda model: make_solver(args.solver, model, **options),
            limb=args.limb, n=args.n, seed=args.seed, progress=step)
    if out is not None:
        write_atomic(out, csv_text(result.rows()))
    summary = result.summary()
    print(json.dumps(summary, indent=2) if args.json else "\n".join(solve_rate_text(summary)))
    return 0


def _cmd_select(args: argparse.Namespace) -> int:
    study = open_study(args.mechanism, progress_bar)
    mechanism = study.mechanism
    trajectory = study.trajectory(args.trajectory, DIFFERENCES["forward"], args.duration_s)
    solvers = check_solver_names(name_list(args.solvers, "--solvers"))
    seeds = tuple(range(args.seed, args.seed + args.seeds))
    total = _runs(solvers, args.seeds) * trajectory.n_points
    criteria = check_criteria(name_list(args.criteria, "--criteria"))
    payload = payload_of(args)
    weights = weights_of(args.weights) if args.weights else None
    with progress_bar(total, f"select {trajectory.name}") as step:
        result = select_scheme(mechanism, trajectory, solvers=solvers, seeds=seeds,
                               solver_options=pso_options(args), workers=args.workers,
                               progress=step, criteria=criteria, payload=payload,
                               weights=weights, motors=motors_of(args),
                               study_defaults=study.defaults)
    print(json.dumps(selection_json(result, mechanism), indent=2) if args.json
          else selection_text(result, args.top))
    return 0


def _cmd_statics(args: argparse.Namespace) -> int:
    study = open_study(args.mechanism, progress_bar)
    mechanism = study.mechanism
    payload = payload_of(args)
    if payload is None:
        raise CliError("statics needs --payload-kg")
    q, where = statics_configuration(mechanism, args.configuration, study.defaults)
    centre, rotation = mechanism.closure.closed_pose(q)
    schemes = study.candidates()
    statics = scheme_statics(mechanism, schemes, q[None], centre[None], rotation[None], payload)
    print(json.dumps(statics_report_json(mechanism, where, q, centre, payload, statics), indent=2)
          if args.json else statics_text(mechanism, where, centre, payload, schemes, statics,
                                         args.top))
    return 0


def _cmd_home(args: argparse.Namespace) -> int:
    out = check_output_file(args.out, force=args.force) if args.out is not None else None
    mechanism = get_mechanism(args.mechanism)
    home_platform_pose(mechanism)  # neither homes nor a platform pose: one line, no search
    with progress_bar(len(mechanism.limbs), "home search", unit="limb") as step:
        result = find_home(mechanism, seed=args.seed, progress=step)
    if out is not None:
        write_atomic(out, json.dumps({"q": result.q.tolist()}, indent=2) + "\n")
    if args.json:
        print(json.dumps(result.as_json(), indent=2))
    else:
        print("\n".join(home_text(mechanism, result)))
        if out is not None:
            print(f"configuration written to {out}")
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
    from dualarm_opt.cluster import connect
    from dualarm_opt.design.spec import DesignSpecError, load_design_spec
    from dualarm_opt.report.design import design_text, write_design

    spec = load_design_spec(args.spec)
    if args.grid is not None and len(spec.parameters) < 2:
        raise DesignSpecError(f"--grid needs two design parameters; {args.spec} has one")
    files = ["design.json", "paths.csv", *(["grid.csv", "grid.png"] if args.grid else [])]
    folder = ResultFolder(args.out, files)
    with connect(workers=args.workers) as client:
        result, ranked, scheme = _design_optimum(spec, client)
        grid, defaults = (_design_grid(spec, scheme, result.parameters, args.grid, client)
                          if args.grid is not None else (None, {}))
    with folder:
        write_design(folder, build_mechanism(spec.mechanism, result.parameters), spec,
                     result, grid, ranked, defaults)
    print("\n".join(design_text(result, grid)))
    print(f"results written to {folder.out}")
    return 0


def _design_optimum(spec: DesignSpec, client: Any
                    ) -> tuple[DesignResult, tuple[CandidateDesign, ...], tuple[int, ...]]:
    """The design of the spec's scheme, or of every candidate (ranked; the best first)."""
    from dualarm_opt.design import DesignInfeasibleError, design, design_candidates

    options: dict[str, Any] = {"starts": spec.starts, "seed": spec.seed, "start": spec.start,
                               "min_margin": spec.min_margin, "limit_margin": spec.limit_margin,
                               "payload": spec.payload, "client": client}
    if spec.scheme is not None:
        with progress_bar(spec.starts, "design starts", unit="start") as step:
            result = design(spec.mechanism, spec.trajectories, spec.scheme, spec.objective,
                            spec.parameters, progress=step, **options)
        return result, (), spec.scheme
    with progress_bar(None, "candidates x starts", unit="start") as step:
        ranked = design_candidates(spec.mechanism, spec.trajectories, spec.objective,
                                   spec.parameters, progress=step, **options)
    if ranked[0].result is None:
        raise DesignInfeasibleError(f"no candidate scheme has a feasible design: "
                                    f"{ranked[0].error}", ())
    return ranked[0].result, ranked, ranked[0].scheme


def _design_grid(spec: DesignSpec, scheme: tuple[int, ...], optimum: dict[str, float],
                 per_axis: int, client: Any) -> tuple[GridResult, dict[str, float]]:
    """The fixed-design grid of the first two parameters (the others at the optimum)."""
    from dualarm_opt.design import DesignProblem, design_setup
    from dualarm_opt.design.grid import design_grid

    problem = DesignProblem(design_setup(
        spec.mechanism, spec.trajectories, scheme, spec.objective, spec.parameters,
        min_margin=spec.min_margin, limit_margin=spec.limit_margin, payload=spec.payload))
    shape = problem.parametric
    with progress_bar(per_axis ** 2, "grid") as step:
        grid = design_grid(problem, per_axis, shape.names[:2], others=optimum, client=client,
                           progress=step)
    return grid, shape.values(shape.defaults)


def _cmd_examples(args: argparse.Namespace) -> int:
    from dualarm_opt.examples import EXAMPLE_FILES, copy_examples

    paths = copy_examples(args.out, force=args.force)
    width = max(len(p.name) for p in paths)
    print(f"copied {len(paths)} example files into {args.out}:")
    print("\n".join(f"  {p.name:<{width}}  {EXAMPLE_FILES[p.name]}" for p in paths))
    print(f"try: dualarm-opt schemes --mechanism {Path(args.out) / 'dual_panda.toml'} --top 5")
    return 0


def _cmd_cache(args: argparse.Namespace) -> int:
    from dualarm_opt.compiled import CACHE_DIR_VARIABLE, cache_summary, clear_cache

    removed = clear_cache() if args.clear else None
    summary = cache_summary()
    if args.json:
        print(json.dumps({"folder": None if summary.folder is None else str(summary.folder),
                          "libraries": summary.libraries, "failed": summary.failed,
                          "size_bytes": summary.size_bytes, "removed": removed}, indent=2))
        return 0
    if summary.folder is None:
        print(f"the compiled-code cache is off ({CACHE_DIR_VARIABLE}); each process compiles "
              "its functions in a temporary folder")
        return 0
    if removed is not None:
        print(f"removed {removed} files from {summary.folder}")
    print(f"compiled-code cache: {summary.folder}\n"
          f"  {summary.libraries} libraries, {summary.size_bytes / 1e6:.1f} MB; "
          f"{summary.failed} failed builds kept on the interpreter\n"
          f"  ({CACHE_DIR_VARIABLE} moves it, 'off' turns it off; --clear empties it)")
    return 0


def _cmd_paper(args: argparse.Namespace) -> int:
    # The study draws figures: matplotlib is imported only for this command.
    from dualarm_opt.paper.study import paper_text, run_paper_study
    from dualarm_opt.paper.trajectories import PAPER_POINTS, PAPER_TRAJECTORIES

    solvers = ("pso", "ipopt")
    seeds = tuple(range(args.seed, args.seed + args.seeds))
    total = len(PAPER_TRAJECTORIES) * _runs(solvers, args.seeds) * PAPER_POINTS
    with progress_bar(total, "paper study") as step:
        study = run_paper_study(args.out, solvers=solvers, seeds=seeds,
                                solver_options=pso_options(args), workers=args.workers,
                                progress=step)
    print("\n".join(paper_text(study)))
    return 0


#: Each command's function, by the name ``build_parser`` gives it.
COMMANDS: dict[str, Callable[[argparse.Namespace], int]] = {
    "schemes": _cmd_schemes, "ik": _cmd_ik, "dynamics": _cmd_dynamics,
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
    except (IKFailedError, DesignInfeasibleError) as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 1
    except DualArmOptError as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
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


if __name__ == "__main__":
    sys.exit(main())
