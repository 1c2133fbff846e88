"""Sphinx configuration of the mountctl documentation.

Build (offline, warnings as errors)::

    sphinx-build -W --keep-going -b html docs docs/_build/html

The gallery runs the ``analyses/`` scripts at quick settings (``MOUNTCTL_DOCS_FULL=1`` for
the full ones); MathJax is served from the ``sphinx-mathjax-offline`` package, so nothing is
fetched at build or reading time.
"""

from __future__ import annotations

import os
import re
import sys
from pathlib import Path

os.environ.setdefault("MPLBACKEND", "Agg")

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE / "_ext"))
sys.path.insert(0, str(ROOT))

import gallery_support  # noqa: E402

import mountctl  # noqa: E402

project = "mountctl"
author = "the mountctl developers"
copyright = "2026, the mountctl developers"
release = mountctl.__version__
version = ".".join(release.split(".")[:2])

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "numpydoc",
    "sphinx_gallery.gen_gallery",
    "sphinx_copybutton",
    "myst_parser",
    "matplotlib.sphinxext.plot_directive",
    "sphinx-mathjax-offline",
    "mountctl_exec",
    "reexports",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "**/*.inc.rst", "_gallery_src", "Thumbs.db", ".DS_Store"]
templates_path = ["_templates"]

# -- MathJax, bundled: sphinx-mathjax-offline copies MathJax 3 into _static/mathjax ----------
mathjax_path = "mathjax/tex-chtml.js"

# -- API reference ---------------------------------------------------------------------------
autosummary_generate = True
autosummary_imported_members = False
# Each object is documented once, in the module that defines it; a module's page lists the
# names of its ``__all__`` (the template filters by ``module_all``), and every public
# submodule is recursed into, whether or not its package re-exports it.
autosummary_ignore_module_all = True


def _module_all() -> dict:
    """``__all__`` of every module of the package (``None`` where a module has none)."""
    import importlib
    import pkgutil
    import types

    # ``python -m`` entry points run the command line when imported: never import them
    for name in ("mountctl.__main__", "mountctl.cli.__main__"):
        stub = types.ModuleType(name)
        stub.__sphinx_mock__ = True
        sys.modules.setdefault(name, stub)
    table = {"mountctl": list(mountctl.__all__)}
    for info in pkgutil.walk_packages(mountctl.__path__, "mountctl."):
        if info.name.rsplit(".", 1)[-1] == "__main__":
            continue
        module = importlib.import_module(info.name)
        table[info.name] = list(getattr(module, "__all__", [])) or None
    import mountctl_cli

    table["mountctl_cli"] = list(mountctl_cli.__all__)
    return table


def _module_extra(table: dict) -> tuple[dict, dict]:
    """Per module: re-exported names (canonical, documented elsewhere), and names defined in
    it that autosummary cannot reach because a same-named function shadows the module in its
    package (``mountctl.powertrain.modes`` is both)."""
    import importlib
    import inspect

    links: dict = {}
    shadowed: dict = {}
    for name, public in table.items():
        if not public:
            continue
        module = importlib.import_module(name)
        parent, _, last = name.rpartition(".")
        hidden = bool(parent) and not inspect.ismodule(
            getattr(importlib.import_module(parent), last, None)
        )
        for item in public:
            obj = getattr(module, item, None)
            if not (inspect.isfunction(obj) or inspect.isclass(obj)):
                continue
            home = getattr(obj, "__module__", name)
            canonical = f"{home}.{obj.__qualname__}"
            if home == name and hidden:
                kind = "autoclass" if inspect.isclass(obj) else "autofunction"
                shadowed.setdefault(name, []).append((kind, canonical))
            elif home != name and item in (table.get(home) or []):
                links.setdefault(name, []).append(canonical)
    return links, shadowed


_ALL = _module_all()
_LINKS, _SHADOWED = _module_extra(_ALL)
autosummary_context = {"module_all": _ALL, "module_links": _LINKS, "module_shadowed": _SHADOWED}
autodoc_typehints = "none"  # the numpydoc Parameters sections carry the types and units
autodoc_default_options = {"member-order": "bysource"}
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_validation_checks: set = set()

# -- the figures of the user guide (``.. plot::``), run at build time -----------------------
plot_include_source = True
plot_html_show_source_link = False
plot_html_show_formats = False
plot_formats = [("png", 96)]
plot_rcparams = {"figure.figsize": (6.4, 4.0)}

# -- gallery: the analyses/ scripts ----------------------------------------------------------
gallery_support.copy_sources(ROOT / "analyses", HERE / "_gallery_src")
sphinx_gallery_conf = {
    "examples_dirs": "_gallery_src",
    "gallery_dirs": "auto_examples",
    "filename_pattern": r".*\.py",
    "reset_argv": "gallery_support.reset_argv",
    "image_scrapers": ("matplotlib", "gallery_support.png_scraper"),
    "within_subsection_order": "gallery_support.Order",
    "download_all_examples": False,
    "remove_config_comments": True,
    "abort_on_example_error": False,
    "only_warn_on_example_error": False,
    "show_memory": False,
    "min_reported_time": 1,
    "write_computation_times": False,
}

# -- HTML ------------------------------------------------------------------------------------
html_theme = "pydata_sphinx_theme"
html_title = f"mountctl {release}"
html_static_path = ["_static"]
html_css_files = ["mountctl.css"]
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "navbar_end": ["theme-switcher", "navbar-icon-links"],
}
html_last_updated_fmt = None
html_show_sourcelink = False
html_copy_source = False

# -- cross-references: every internal reference must resolve --------------------------------
# (``reexports`` resolves references to re-exported names at the defining module.) No
# intersphinx inventories are fetched (the build is offline), so references into the standard
# library and the third-party packages cannot resolve: they are the ignored ones below.
nitpicky = True
_EXTERNAL = (
    r"(numpy|np|scipy|control|ct|casadi|ca|pandas|pd|matplotlib|plt|skfem|dask|distributed"
    r"|dataclasses|functools|concurrent|collections|typing|pathlib|os|io|argparse|warnings"
    r"|json|tomllib|enum|abc|contextlib|multiprocessing|threading|numbers)(\..*)?"
)
nitpick_ignore_regex = [
    (r"py:.*", _EXTERNAL),
    # builtins
    (
        r"py:.*",
        r"(int|float|str|bool|complex|dict|list|tuple|set|bytes|object|type|None"
        r"|callable|Exception|ValueError|TypeError|RuntimeError|UserWarning|Warning"
        r"|KeyboardInterrupt|OSError|SystemExit|BaseException|ArithmeticError)",
    ),
    # private names (a leading underscore) are not part of the API reference
    (r"py:.*", r"(.*\.)?_[A-Za-z]\w*(\..*)?"),
]

# -- plain-text absolute values in docstrings ----------------------------------------------
# Docstrings write absolute values plainly (|K*|, |x|), as a terminal shows them; reST would read
# |...| as a substitution, so the build shows them as literals (math and code blocks excepted).
_ABS = re.compile(r"(?<![\w`\\|])\|([^|`\n]{1,60}?)\|(?![\w`_|])")
_LITERAL = re.compile(r"(``.+?``|`[^`]*`)")


def _escape_abs(line: str) -> str:
    parts = _LITERAL.split(line)
    return "".join(p if i % 2 else _ABS.sub(r"``|\1|``", p) for i, p in enumerate(parts))


def _literal_absolute_values(app, what, name, obj, options, lines):
    text = "\n".join(lines)
    out, block, indent = [], False, 0
    for line in text.split("\n"):
        stripped = line.lstrip()
        width = len(line) - len(stripped)
        if block and stripped and width <= indent:
            block = False
        if not block:
            starts_block = stripped.startswith(".. ") or stripped.endswith("::")
            if not stripped.startswith(".. ") and ":math:" not in line:
                if not stripped.startswith(">>>"):
                    line = _escape_abs(line)
            if starts_block:
                block, indent = True, width
        out.append(line)
    lines[:] = out


def setup(app):
    app.connect("autodoc-process-docstring", _literal_absolute_values, priority=400)
