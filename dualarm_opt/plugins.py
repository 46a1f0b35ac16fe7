"""Registries filled from entry points: the built-ins and third-party plugins by one route.

Each registry (mechanisms, trajectories, solvers) reads one entry-point group
(:data:`GROUPS`). ``dualarm_opt`` lists its own built-ins in those groups of its
``pyproject.toml``; a plugin package lists its own in its ``pyproject.toml`` the
same way (see the docs page *Plugin packages*). Importing ``dualarm_opt``
registers nothing: the first read of a registry (a lookup, ``in``, a listing)
loads every entry point of its group, once per process, under a lock; a Dask
worker, which imports the package fresh, loads them at its first lookup too.

Order: ``dualarm_opt``'s entry points first, then the other distributions' by
distribution name, each distribution's in the order of its metadata
(alphabetical, as setuptools writes them). A name is registered once: two
distributions offering it, or a :meth:`Registry.add` of a name taken, are
refused. An entry point that fails to load, or gives an object its group does
not take, raises :class:`~dualarm_opt.exceptions.PluginError` naming the entry
point and its distribution.
"""

from __future__ import annotations

import re
import threading
from collections.abc import Callable, Iterable, Iterator, Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from dualarm_opt.exceptions import InvalidParameterError, PluginError, UnknownNameError

if TYPE_CHECKING:
    from importlib.metadata import EntryPoint

#: The value type of a registry.
T = TypeVar("T")

#: The entry-point groups of the registries, by what they hold.
GROUPS = {"mechanism": "dualarm_opt.mechanisms", "trajectory": "dualarm_opt.trajectories",
          "solver": "dualarm_opt.solvers"}
#: The distribution whose entry points are the built-ins (its normalised name).
OWN_DISTRIBUTION = "dualarm-opt"
#: One lock for every registry: a plugin's import that reads another registry cannot
#: deadlock against a thread loading that one.
_LOCK = threading.RLock()


def _distribution_name(entry_point: EntryPoint) -> str:
    """The normalised name of the distribution that declares ``entry_point`` (PEP 503)."""
    dist = entry_point.dist
    return "" if dist is None else re.sub(r"[-_.]+", "-", dist.name).lower()


def _source(entry_point: EntryPoint) -> str:
    """The distribution that declares ``entry_point``, as ``"name version"``."""
    dist = entry_point.dist
    return "no known distribution" if dist is None else f"{dist.name} {dist.version}"


def _describe(entry_point: EntryPoint) -> str:
    """``entry_point`` as the errors name it: its line and its distribution."""
    return (f"entry point '{entry_point.name} = {entry_point.value}' of distribution "
            f"'{_source(entry_point)}'")


def _group_entry_points(group: str) -> list[EntryPoint]:
    """The entry points of ``group`` in the registries' order (see the module).

    Raises
    ------
    ~dualarm_opt.exceptions.PluginError
        When two distributions declare one name, or ``dualarm_opt`` itself
        declares none (its metadata is missing or stale: it is not installed).
    """
    from importlib.metadata import entry_points  # 20 ms: imported on first use only

    found = sorted(entry_points(group=group),
                   key=lambda ep: (_distribution_name(ep) != OWN_DISTRIBUTION,
                                   _distribution_name(ep)))
    if not any(_distribution_name(ep) == OWN_DISTRIBUTION for ep in found):
        raise PluginError(
            f"dualarm_opt declares no entry point of group {group!r}: its metadata is missing "
            "or out of date; install the package (pip install -e . in a checkout)",
            group, "", ("dualarm_opt",))
    seen: dict[str, EntryPoint] = {}
    for entry_point in found:
        first = seen.setdefault(entry_point.name, entry_point)
        if first is not entry_point:
            raise PluginError(
                f"two distributions offer {entry_point.name!r} in group {group!r}: "
                f"{_describe(first)} and {_describe(entry_point)}; uninstall one of them",
                group, entry_point.name, (_source(first), _source(entry_point)))
    return found


class Registry(Mapping[str, T]):
    """Named objects of one kind, read-only, loaded from an entry-point group on first read.

    Parameters
    ----------
    kind
        What it holds, as the errors say (``"mechanism"``).
    check
        Given an entry point's name and loaded object, the registry's value;
        raises :class:`TypeError`, saying why, for an object the group does
        not take.
    group
        The entry-point group it loads; by default that of ``kind`` in :data:`GROUPS`.
    """

    def __init__(self, kind: str, check: Callable[[str, object], T], group: str = "") -> None:
        self.kind = kind
        self.group = group or GROUPS[kind]
        self._check = check
        self._entries: dict[str, T] = {}
        self._origins: dict[str, str] = {}
        self._loaded = False
        self._loading = False

    def __repr__(self) -> str:
        return f"<registry of {self.kind}s, entry-point group {self.group!r}>"

    @property
    def loaded(self) -> bool:
        """Whether the group's entry points are loaded (it is on the first read)."""
        return self._loaded

    def __getitem__(self, name: str) -> T:
        """The entry ``name``; :class:`~dualarm_opt.exceptions.UnknownNameError` if none."""
        self.load()
        if name not in self._entries:
            raise UnknownNameError(self.kind, name, self._entries)
        return self._entries[name]

    def __contains__(self, name: object) -> bool:
        self.load()
        return name in self._entries

    def __iter__(self) -> Iterator[str]:
        self.load()
        return iter(tuple(self._entries))

    def __len__(self) -> int:
        self.load()
        return len(self._entries)

    def origin(self, name: str) -> str:
        """Where the entry ``name`` came from: its entry point, or the function that added it."""
        if name not in self:
            raise UnknownNameError(self.kind, name, self._entries)
        return self._origins[name]

    def add(self, name: str, value: T, origin: str = "Registry.add") -> None:
        """Register ``value`` as ``name`` in this process, after the entry points.

        Raises
        ------
        ~dualarm_opt.exceptions.InvalidParameterError
            When ``name`` is registered already.
        """
        with _LOCK:
            self.load()
            if name in self._entries:
                raise InvalidParameterError(
                    f"a {self.kind} named {name!r} is registered already "
                    f"({self._origins[name]}); register the new one under another name")
            self._entries[name] = value
            self._origins[name] = origin

    def load(self) -> None:
        """Load the group's entry points, once (the first read does it).

        A plugin whose import reads this registry sees the entries loaded so
        far. After a failure nothing of the group is kept, and the next read
        tries again.

        Raises
        ------
        ~dualarm_opt.exceptions.PluginError
            When an entry point fails to load or gives an object the group does
            not take, or when two distributions offer one name.
        """
        if self._loaded:
            return
        with _LOCK:
            if self._loaded or self._loading:
                return
            self._loading = True
            before = (dict(self._entries), dict(self._origins))
            try:
                self._add_all(_group_entry_points(self.group))
            except BaseException:
                self._entries, self._origins = before
                raise
            finally:
                self._loading = False
            self._loaded = True

    def _add_all(self, entry_points: Iterable[EntryPoint]) -> None:
        for entry_point in entry_points:
            value = self._load_one(entry_point)
            if entry_point.name in self._entries:
                raise PluginError(
                    f"{_describe(entry_point)} offers the {self.kind} {entry_point.name!r}, "
                    f"registered already ({self._origins[entry_point.name]})",
                    self.group, entry_point.name, (_source(entry_point),))
            self._entries[entry_point.name] = value
            self._origins[entry_point.name] = _describe(entry_point)

    def _load_one(self, entry_point: EntryPoint) -> T:
        """The registry's value of one entry point."""
        try:
            loaded = entry_point.load()
        except Exception as exc:
            raise PluginError(
                f"{_describe(entry_point)} (group {self.group!r}) failed to load: "
                f"{type(exc).__name__}: {exc}",
                self.group, entry_point.name, (_source(entry_point),)) from exc
        try:
            return self._check(entry_point.name, loaded)
        except TypeError as exc:
            raise PluginError(
                f"{_describe(entry_point)} (group {self.group!r}) is not a {self.kind} "
                f"plugin: {exc}", self.group, entry_point.name, (_source(entry_point),)) from exc


def what(loaded: object) -> str:
    """``loaded`` as an error names it: ``"the class X"``, ``"int 42"``."""
    if isinstance(loaded, type):
        return f"the class {loaded.__qualname__}"
    shown = repr(loaded)
    return f"{type(loaded).__name__} {shown if len(shown) <= 40 else shown[:37] + '...'}"


def callable_plugin(name: str, loaded: object) -> Callable[[], Any]:
    """Check for a :class:`Registry`: ``loaded`` must be a callable (a builder).

    Raises
    ------
    TypeError
        When it is not.
    """
    if not callable(loaded):
        raise TypeError(f"it must name a function taking no arguments, got {what(loaded)}")
    return loaded
