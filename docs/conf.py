"""Sphinx configuration of the dualarm_opt documentation."""

from __future__ import annotations

import atexit
import os
import shutil
import tempfile
from pathlib import Path

from sphinx.ext.napoleon import docstring as napoleon_docstring
from sphinx.util import inspect as sphinx_inspect

import dualarm_opt

# The pages that run sweeps and designs start local Dask clusters: their scratch space
# goes into a folder of this build's, removed when the build ends (nothing is left in
# the temporary directory). The kernels that execute the pages inherit the variable.
_DASK_SCRATCH = tempfile.mkdtemp(prefix="dualarm-docs-dask-")
os.environ["DASK_TEMPORARY_DIRECTORY"] = _DASK_SCRATCH
atexit.register(shutil.rmtree, _DASK_SCRATCH, ignore_errors=True)

HERE = Path(__file__).parent

project = "dualarm_opt"
author = "dualarm_opt developers"
copyright = "2026, dualarm_opt developers"
release = dualarm_opt.__version__
version = release

extensions = [
    "myst_nb",
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "sphinx-mathjax-offline",  # a local copy of MathJax in _static: no asset from the internet
    "sphinx.ext.viewcode",
]
html_theme = "furo"
html_title = f"dualarm_opt {release}"
html_static_path = ["_static"]
html_css_files = ["code.css"]
exclude_patterns = ["_build", "jupyter_execute", "**.ipynb_checkpoints"]
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence"]
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}

# Docstrings: NumPy convention (enforced by ruff), type hints shown in the descriptions.
napoleon_google_docstring = False
napoleon_numpy_docstring = True
napoleon_use_rtype = False
autodoc_typehints = "description"
autodoc_member_order = "bysource"
autodoc_default_options = {"members": True, "show-inheritance": True}
# The library's annotations are strings (``from __future__ import annotations``): these
# names stay names on the pages instead of numpy's expansions (``ArrayLike`` is a union
# of six private numpy types, ``FloatArray`` an ``ndarray[tuple[Any, ...], dtype[float64]]``).
autodoc_type_aliases = {"FloatArray": "dualarm_opt.arrays.FloatArray",
                        "ArrayLike": "numpy.typing.ArrayLike"}
# Links to the library's own types show their short names (the link holds the full path).
python_use_unqualified_type_names = True
# Every reference to the library must resolve to its API entry.
nitpicky = True
# The build is offline, so it has no intersphinx inventories of Python, numpy, CasADi,
# matplotlib, pyarrow or Dask: their names in signatures stay plain text.
_EXTERNAL = (r"(collections\.abc|typing|pathlib|argparse|abc|contextlib|builtins|numpy"
             r"|casadi|matplotlib|pyarrow|distributed|concurrent\.futures)(\.\w+)*"
             r"|ArrayLike|NDArray|Path|ca\.(SX|MX|DM|Function)|np\.(ndarray|dtype|int64|bool_)"
             r"|bool|int|float|str|bytes|tuple|list|dict|object|of|optional"
             r"|Figure|xml\.etree\.ElementTree\.Element")
nitpick_ignore_regex = [
    (r"py:(class|obj|data|func|meth|attr)", _EXTERNAL),
]


def _alias_name(self: sphinx_inspect.TypeAliasForwardRef) -> str:
    """An alias of ``autodoc_type_aliases`` shown by its name inside a union too.

    Sphinx names an alias that is a whole annotation, but inside ``FloatArray |
    None`` it prints the placeholder's repr, ``TypeAliasForwardRef('...')``.
    """
    return self.name


sphinx_inspect.TypeAliasForwardRef.__repr__ = _alias_name  # type: ignore[method-assign]


def _inline_attribute(self: object) -> tuple[str, list[str]]:
    """An attribute's docstring, whole: no "type: text" split of its first line.

    Napoleon reads ``"Bounds: a payload above ..."`` in a constant's or a
    property's docstring as the type ``Bounds``; the library's types come from
    its annotations, and its first lines are sentences that may hold a colon.
    """
    lines = self._lines  # type: ignore[attr-defined]
    first = lines.next()
    return "", type(self)([first, *self._dedent(self._consume_to_end())],  # type: ignore[attr-defined]
                          self._config).lines()  # type: ignore[attr-defined]


napoleon_docstring.GoogleDocstring._consume_inline_attribute = _inline_attribute  # type: ignore[method-assign]

# Notebooks: executed at build time (outputs are not stored); a failing cell fails the build.
# Their kernels inherit this environment: a caller's MPLBACKEND=Agg would keep every figure
# off the page, so the kernels get IPython's inline backend.
os.environ.pop("MPLBACKEND", None)
nb_execution_mode = "force"
nb_execution_raise_on_error = True
nb_execution_timeout = 600
nb_merge_streams = True



def _copy_notebooks(app: object) -> None:
    """Copy ../notebooks next to the sources when a build starts (not when conf.py is imported)."""
    target = HERE / "notebooks"
    if target.exists():
        shutil.rmtree(target)
    shutil.copytree(HERE.parent / "notebooks", target, ignore=shutil.ignore_patterns(".*"))


def setup(app: object) -> None:
    app.connect("config-inited", lambda app, config: _copy_notebooks(app))  # type: ignore[attr-defined]
