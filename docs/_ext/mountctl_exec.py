"""The ``mountctl-run`` directive: run Python code at build time and show its output.

Each document has one namespace, shared by its ``mountctl-run`` blocks in order. The code is
shown (unless ``:hide-code:``), then what it printed: as a literal block, or parsed as reST
with ``:rst:`` (for tables the code computes). An exception in the code is a build warning
with the traceback, so ``sphinx-build -W`` fails on a page whose code no longer runs.
"""

from __future__ import annotations

import contextlib
import io
import traceback
from typing import ClassVar

from docutils import nodes
from docutils.parsers.rst import directives
from docutils.statemachine import StringList
from sphinx.util import logging
from sphinx.util.docutils import SphinxDirective
from sphinx.util.nodes import nested_parse_with_titles

logger = logging.getLogger(__name__)
_namespaces: dict[str, dict] = {}


class RunBlock(SphinxDirective):
    has_content = True
    option_spec: ClassVar[dict] = {"hide-code": directives.flag, "rst": directives.flag}

    def run(self):
        import matplotlib.pyplot as plt

        code = "\n".join(self.content)
        ns = _namespaces.setdefault(self.env.docname, {"__name__": "__docs__"})
        out = io.StringIO()
        try:
            with contextlib.redirect_stdout(out):
                exec(compile(code, f"<{self.env.docname}: mountctl-run>", "exec"), ns)
        except Exception:
            logger.warning(
                "mountctl-run: the code raised\n%s",
                traceback.format_exc(),
                location=self.get_location(),
            )
        finally:
            plt.close("all")
        result = []
        if "hide-code" not in self.options:
            block = nodes.literal_block(code, code, language="python")
            result.append(block)
        text = out.getvalue().rstrip()
        if text and "rst" in self.options:
            holder = nodes.section()
            holder.document = self.state.document
            nested_parse_with_titles(
                self.state, StringList(text.splitlines(), "<mountctl-run>"), holder
            )
            result.extend(holder.children)
        elif text:
            block = nodes.literal_block(text, text, language="none", classes=["mountctl-output"])
            result.append(block)
        return result


def _purge(app, env, docname):
    _namespaces.pop(docname, None)


def _read(app, docname, source):
    _namespaces.pop(docname, None)


def setup(app):
    app.add_directive("mountctl-run", RunBlock)
    app.connect("env-purge-doc", _purge)
    app.connect("source-read", _read)
    return {"parallel_read_safe": False, "parallel_write_safe": True}
