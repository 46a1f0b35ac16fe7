"""Command-line interface ``dualarm-opt``.

Bad input ends with one line on stderr and exit code 2, never a traceback.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable, Sequence
from typing import Any

from dualarm_opt.exceptions import DualArmOptError, UnknownNameError
from dualarm_opt.model import DualArmRobot, FloatArray, load_configuration
from dualarm_opt.screws import (
    DEFAULT_MIN_SCORE,
    DEFAULT_PER_ARM,
    InputScheme,
    SchemeEnumeration,
    enumerate_schemes,
)

PROG = "dualarm-opt"
NAMED_CONFIGURATIONS: dict[str, Callable[[DualArmRobot], FloatArray]] = {
    "paper-initial": lambda robot: robot.initial_configuration(),
}


class CliError(DualArmOptError):
    """A command-line argument is invalid."""


def _configuration(robot: DualArmRobot, spec: str) -> FloatArray:
    if spec in NAMED_CONFIGURATIONS:
        return NAMED_CONFIGURATIONS[spec](robot)
    if spec.endswith(".json"):
        return load_configuration(spec)
    raise UnknownNameError("configuration", spec, [*NAMED_CONFIGURATIONS, "FILE.json"])


def scheme_json(scheme: InputScheme) -> dict[str, Any]:
    """JSON form of a scheme: 1-based joints and score."""
    return {"joints": list(scheme.joints), "score": scheme.score}


def scheme_table(
    schemes: Sequence[InputScheme], extra: dict[str, Sequence[str]] | None = None
) -> str:
    """Plain-text table of schemes: joints, paper labels, score and extra columns."""
    extra = extra or {}
    header = f"{'#':>3}  {'joints':<27}  {'labels':<31}  {'score':>5}"
    header += "".join(f"  {name:>14}" for name in extra)
    lines = [header, "-" * len(header)]
    for k, s in enumerate(schemes):
        joints = " ".join(f"{j:>2}" for j in s.joints)
        row = f"{k + 1:>3}  {joints:<27}  {s.label:<31}  {s.score:>5}"
        row += "".join(f"  {values[k]:>14}" for values in extra.values())
        lines.append(row)
    return "\n".join(lines)


def enumeration_summary(result: SchemeEnumeration) -> str:
    """Counts and Table-2-like listing of an enumeration."""
    return "\n".join(
        [
            f"passive sets tried:    {result.n_subsets}",
            f"rank-6 passive sets:   {result.rank6_count}   (paper: 158)",
            f"balanced ({result.per_arm} per arm):  {len(result.balanced)}   (paper: 58)",
            f"candidates (>= {result.min_score}):   {len(result.candidates)}   (paper: 26)",
            "",
            "Balanced schemes (Table 2 order):",
            scheme_table(
                result.balanced,
                {"conditioning": [f"{result.conditioning[s]:.3e}" for s in result.balanced]},
            ),
        ]
    )


def _cmd_schemes(args: argparse.Namespace) -> int:
    robot = DualArmRobot()
    result = enumerate_schemes(
        robot, _configuration(robot, args.configuration),
        min_score=args.min_score, per_arm=args.per_arm,
    )
    if args.json:
        print(json.dumps({
            "configuration_rad": result.configuration_rad.tolist(),
            "n_subsets": result.n_subsets,
            "rank6_count": result.rank6_count,
            "balanced": [scheme_json(s) for s in result.balanced],
            "candidates": [scheme_json(s) for s in result.candidates],
        }, indent=2))
    else:
        print(enumeration_summary(result))
    return 0


def _cmd_paper(args: argparse.Namespace) -> int:
    robot = DualArmRobot()
    print(enumeration_summary(enumerate_schemes(robot, robot.initial_configuration())))
    return 0


def _non_negative_int(text: str) -> int:
    value = int(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {value}")
    return value


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``dualarm-opt``."""
    parser = argparse.ArgumentParser(
        prog=PROG, description="Actuator input scheme selection for a dual-arm robot."
    )
    sub = parser.add_subparsers(dest="command", required=True)

    schemes = sub.add_parser("schemes", help="enumerate valid input schemes (screw theory)")
    schemes.add_argument(
        "--configuration", default="paper-initial",
        help="paper-initial or a JSON file {\"q\": [14 angles, rad]} (default: paper-initial)",
    )
    schemes.add_argument("--min-score", type=_non_negative_int, default=DEFAULT_MIN_SCORE,
                         help=f"candidate score threshold (default {DEFAULT_MIN_SCORE})")
    schemes.add_argument("--per-arm", type=_non_negative_int, default=DEFAULT_PER_ARM,
                         help=f"actuators per arm of a balanced scheme (default {DEFAULT_PER_ARM})")
    schemes.add_argument("--json", action="store_true", help="print one JSON object")
    schemes.set_defaults(func=_cmd_schemes)

    paper = sub.add_parser("paper", help="reproduce the paper's study")
    paper.set_defaults(func=_cmd_paper)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; return the exit code (0 success, 1 failure, 2 bad input)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args))
    except DualArmOptError as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
