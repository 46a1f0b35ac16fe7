"""The package's layers hold: the import-linter contract of ``pyproject.toml``, and no cycle."""

from __future__ import annotations

from pathlib import Path

import grimp
import pytest
from importlinter.cli import lint_imports

ROOT = Path(__file__).resolve().parent.parent
def test_the_layers_contract_is_kept(monkeypatch: pytest.MonkeyPatch) -> None:
    """Each layer imports only the ones below it (docs/architecture.md); only cli, app the paper."""
    monkeypatch.chdir(ROOT)  # the contract is read from the project's pyproject.toml
    assert lint_imports(no_cache=True) == 0


def _cycles(graph: grimp.ImportGraph) -> list[list[str]]:
    """The strongly connected sets of more than one module (Tarjan's algorithm, iterative)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    cycles = []
    for root in sorted(graph.modules):
        if root in index:
            continue
        work = [(root, iter(sorted(graph.find_modules_directly_imported_by(root))))]
        index[root] = low[root] = len(index)
        stack.append(root)
        while work:
            module, imported = work[-1]
            step = next(imported, None)
            if step is None:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[module])
                if low[module] == index[module]:
                    component = stack[stack.index(module):]
                    del stack[stack.index(module):]
                    if len(component) > 1:
                        cycles.append(sorted(component))
            elif step not in index:
                index[step] = low[step] = len(index)
                stack.append(step)
                work.append((step, iter(sorted(graph.find_modules_directly_imported_by(step)))))
            elif step in stack:
                low[module] = min(low[module], index[step])
    return sorted(cycles)


def test_no_module_imports_itself_through_others() -> None:
    """No import cycle between modules, type-checking imports included."""
    assert _cycles(grimp.build_graph("dualarm_opt", cache_dir=None)) == []


def test_the_cycle_finder_finds_a_cycle() -> None:
    graph = grimp.ImportGraph()
    for importer, imported in (("a", "b"), ("b", "c"), ("c", "a"), ("c", "d"), ("d", "e")):
        graph.add_import(importer=importer, imported=imported)
    assert _cycles(graph) == [["a", "b", "c"]]


#: Most lines of a module: one concept a module, read in one sitting.
MAX_MODULE_LINES = 450
#: The modules over it today, each held at its present length until the architecture
#: issue splits it; a new module over the limit, or one of these growing, fails.
OVERSIZED = {
}


def test_modules_stay_small() -> None:
    lengths = {path.relative_to(ROOT).as_posix(): len(path.read_text().splitlines())
               for path in sorted((ROOT / "dualarm_opt").rglob("*.py"))}
    too_long = {name: n for name, n in lengths.items()
                if n > OVERSIZED.get(name, MAX_MODULE_LINES)}
    assert too_long == {}
    # An entry that no longer needs its allowance is dropped from the list.
    assert {name for name in OVERSIZED if lengths.get(name, 0) <= MAX_MODULE_LINES} == set()
