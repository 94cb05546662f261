"""Sphinx configuration of the roughgas documentation site (`make docs`, tests/test_docs.py).

Sphinx with MyST markdown, numpydoc and the pydata theme: the stack of the scientific Python
ecosystem (NumPy, SciPy, numba, Dask, pandas document themselves this way), so a physicist who
has read those docs finds the same layout here.  Nothing is fetched at build time: no
intersphinx; references into Python, NumPy or SciPy that cannot resolve offline are ignored
by the nitpick patterns below.
"""

import importlib
import os
import re
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
sys.path.insert(0, str(ROOT))  # roughgas, generated: importable without an install too
sys.path.insert(0, str(DOCS / "_ext"))

project = "roughgas"
author = "the roughgas developers"
copyright = "the roughgas developers, MIT licence"  # noqa: A001 (Sphinx's name)
version = release = "0.1.0"

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "roughgas_docs",  # docs/_ext: the scene TOML reference and the figure gallery, built from the code
]

source_suffix = {".md": "markdown"}
exclude_patterns = ["_build", "_ext", "Thumbs.db", ".DS_Store"]
root_doc = "index"

# MyST: $...$ maths, ::: fences, definition lists, anchors for headings down to ###
myst_enable_extensions = ["dollarmath", "colon_fence", "deflist"]
myst_heading_anchors = 3

# The API reference: autodoc reads the docstrings, numpydoc renders their sections.
autodoc_default_options = {"members": True, "member-order": "bysource"}
autodoc_typehints = "none"  # signatures as written; the numpydoc sections carry the types
autosummary_generate = False  # the module pages are written by hand (docs/api/): nothing generated in docs/
numpydoc_show_class_members = False
numpydoc_xref_param_type = False

# numpydoc validation of every public name, on by default (tests/test_docs.py builds with it);
# ROUGHGAS_DOCS_STRICT=0 turns it off while drafting (then docs/_ext/roughgas_docs.py demotes
# warnings located in docstrings to messages).
STRICT_DOCSTRINGS = os.environ.get("ROUGHGAS_DOCS_STRICT", "1") == "1"
numpydoc_validation_checks = {"all", "ES01", "EX01", "SA01"} if STRICT_DOCSTRINGS else set()
API_MODULES = ("roughgas.theory", "roughgas.parameters", "roughgas.coefficients", "roughgas.sonine",
               "roughgas.statistics", "roughgas.collision", "roughgas.dsmc", "roughgas.md", "roughgas.sim",
               "roughgas.sim.protocol", "roughgas.sim.registry", "roughgas.scenes", "roughgas.scenes.scene",
               "roughgas.scenes.plan", "roughgas.scenes.runner", "roughgas.scenes.budget",
               "roughgas.scenes.cost", "roughgas.scenes.baseline", "roughgas.scenes.calibration",
               "roughgas.scenes.executors", "roughgas.scenes.store",
               "roughgas.atlas", "generated")  # fmt: skip


def _imported_names():
    """Names an API module imports without exporting them (np, dataclass, solve_ivp, ...):
    numpydoc sees them while autodoc filters members, but autodoc does not document them."""
    out = set()
    for name in API_MODULES:
        mod = importlib.import_module(name)
        public = getattr(mod, "__all__", None)
        for key, obj in vars(mod).items():
            home = getattr(obj, "__module__", None)
            if (key not in public) if public is not None else (home != name):
                out.add(rf"^{re.escape(name)}\.{re.escape(key)}$")
    return out


numpydoc_validation_exclude = _imported_names() if STRICT_DOCSTRINGS else set()
roughgas_strict_docstrings = STRICT_DOCSTRINGS

# -n (nitpicky): every cross-reference must resolve, except into projects we cannot reach offline
nitpicky = True
nitpick_ignore_regex = [
    (r"py:.*", r"(numpy|np|scipy|mpmath|sympy|numba|dask|distributed|matplotlib)(\..*)?"),
    (r"py:.*", r"(builtins|typing|collections|concurrent|pathlib|dataclasses|enum|abc)(\..*)?"),
    (r"py:.*", r"(int|float|complex|bool|str|bytes|dict|list|tuple|set|frozenset|object|type|None)"),
    (r"py:.*", r"(callable|iterable|sequence|mapping|optional|array_like|ndarray|array|scalar)"),
]

html_theme = "pydata_sphinx_theme"
html_title = "roughgas"
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "secondary_sidebar_items": ["page-toc"],
    "footer_start": ["copyright"],
    "footer_end": ["sphinx-version"],
}
html_context = {"default_mode": "light"}
html_show_sourcelink = False
html_copy_source = False
