"""What ``dualarm-opt cache`` prints: the compiled-code cache's folder, libraries and size."""

from __future__ import annotations

from typing import Any

from dualarm_opt.compiled import CACHE_DIR_VARIABLE, CacheSummary


def cache_json(summary: CacheSummary, removed: int | None) -> dict[str, Any]:
    """The folder (None when the cache is off), its counts and size, and the files removed."""
    return {"folder": None if summary.folder is None else str(summary.folder),
            "libraries": summary.libraries, "failed": summary.failed,
            "size_bytes": summary.size_bytes, "removed": removed}


def cache_text(summary: CacheSummary, removed: int | None) -> list[str]:
    """The folder, its libraries and size, and how to move or clear it; or that it is off."""
    if summary.folder is None:
        return [f"the compiled-code cache is off ({CACHE_DIR_VARIABLE}); each process compiles "
                "its functions in a temporary folder"]
    lines = [] if removed is None else [f"removed {removed} files from {summary.folder}"]
    return [*lines, f"compiled-code cache: {summary.folder}",
            f"  {summary.libraries} libraries, {summary.size_bytes / 1e6:.1f} MB; "
            f"{summary.failed} failed builds kept on the interpreter",
            f"  ({CACHE_DIR_VARIABLE} moves it, 'off' turns it off; --clear empties it)"]
