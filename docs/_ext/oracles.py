"""The test suite's oracles, read for the validation page.

:func:`test_module` imports a test module by path (its oracle helpers and tabulated values are
used as they are, not copied); :func:`index_rst` lists every test module of ``tests/`` with the
first sentence of its docstring, which names its oracle.
"""

from __future__ import annotations

import ast
import importlib.util
import re
from pathlib import Path

TESTS = Path(__file__).resolve().parents[2] / "tests"


def test_module(relpath: str):
    """Import ``tests/<relpath>`` as a module, without pytest's collection."""
    path = TESTS / relpath
    name = "_docs_oracle_" + re.sub(r"\W", "_", relpath)
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _first_sentence(text: str) -> str:
    text = " ".join(text.split())
    m = re.match(r"(.+?[.:])(\s|$)", text)
    return (m.group(1) if m else text).rstrip(":")


def index_rst() -> str:
    """A list-table: each test module and what its docstring says it checks against."""
    rows = []
    for path in sorted(TESTS.rglob("test_*.py")):
        doc = ast.get_docstring(ast.parse(path.read_text(encoding="utf-8"))) or ""
        if not doc:
            tests = [
                n.name
                for n in ast.parse(path.read_text(encoding="utf-8")).body
                if isinstance(n, ast.FunctionDef) and n.name.startswith("test_")
            ]
            doc = "Tests: " + ", ".join(t[5:].replace("_", " ") for t in tests[:6])
            doc += " ..." if len(tests) > 6 else "."
        text = _first_sentence(doc).replace("|", "\\|").replace("*", "\\*")
        rows.append((str(path.relative_to(TESTS.parent)), text))
    out = [".. list-table::", "   :header-rows: 1", "   :widths: 30 70", ""]
    out += ["   * - test module", "     - what it checks, against which oracle"]
    for name, text in rows:
        out += [f"   * - ``{name}``", f"     - {text}"]
    return "\n".join(out)


def table(headers, rows) -> str:
    """A reST list-table of ``rows`` (sequences of cells) under ``headers``, for printing."""
    out = [".. list-table::", "   :header-rows: 1", ""]
    for row in [headers, *rows]:
        cells = [str(c) if str(c) else " " for c in row]
        out.append(f"   * - {cells[0]}")
        out += [f"     - {c}" for c in cells[1:]]
    return "\n".join(out) + "\n"
