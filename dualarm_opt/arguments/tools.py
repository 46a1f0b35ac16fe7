"""The commands that manage files: examples (the shipped ones) and cache (the compiled code)."""

from __future__ import annotations

from typing import Any

from dualarm_opt.arguments.options import command


def add_examples(sub: Any) -> None:
    """The ``examples`` command and its arguments."""
    examples = command(sub, "examples", "Copy the shipped example files (the built-in "
                       "mechanisms' TOML files and URDFs, a sweep spec, a design spec) into a "
                       "folder.", "dualarm-opt examples examples")
    examples.add_argument("out", metavar="DIR",
                          help="the folder to copy them into (created if needed; other files "
                               "in it are left alone)")
    examples.add_argument("--force", action="store_true",
                          help="replace example files already in DIR")


def add_cache(sub: Any) -> None:
    """The ``cache`` command and its arguments."""
    cache = command(sub, "cache", "Show the compiled-code cache (its folder, libraries and "
                    "size), or clear it.", "dualarm-opt cache --clear")
    cache.add_argument("--clear", action="store_true",
                       help="remove every compiled library (the next commands build them "
                            "again, in the background)")
    cache.add_argument("--json", action="store_true", help="print one JSON object")
