"""The ``mountctl`` command line's reference page, generated from the parser it builds."""

from __future__ import annotations

import argparse
import textwrap


def parser() -> argparse.ArgumentParser:
    """The parser of ``mountctl``: every subcommand of :data:`mountctl.cli.COMMANDS`."""
    from mountctl.cli import _parser, commands

    return _parser(commands())


def _subparsers(p):
    for action in p._actions:
        if isinstance(action, argparse._SubParsersAction):
            return action
    return None


def _literal(text: str) -> list[str]:
    return ["::", "", *textwrap.indent(text.rstrip(), "   ").splitlines(), ""]


def _options(p) -> list[str]:
    rows = []
    for action in p._actions:
        if action.help == argparse.SUPPRESS or isinstance(action, argparse._SubParsersAction):
            continue
        names = ", ".join(action.option_strings) or action.dest
        metavar = ""
        if action.option_strings and action.nargs != 0:
            metavar = " " + (p._get_formatter()._format_args(action, action.dest.upper()))
        default = action.default
        shown = "" if default in (None, False, argparse.SUPPRESS) or action.nargs == 0 else default
        text = (action.help or "").replace("%(default)s", str(default)).replace("\n", " ")
        if action.choices and not isinstance(action.choices, dict):
            text += " Choices: " + ", ".join(f"``{c}``" for c in action.choices) + "."
        if shown != "":
            text += f" Default: ``{shown}``."
        rows.append((f"``{names}{metavar}``", text.strip() or " "))
    if not rows:
        return []
    out = [".. list-table::", "   :header-rows: 1", "   :widths: 35 65", ""]
    out += ["   * - option", "     - meaning"]
    for name, text in rows:
        out += [f"   * - {name}", f"     - {text}"]
    return [*out, ""]


def rst() -> str:
    """The reST of the page: the top-level usage, then each subcommand's help and options."""
    p = parser()
    lines = ["Usage", "-----", "", *_literal(p.format_help()), *_options(p)]
    sub = _subparsers(p)
    for name, sp in sorted(sub.choices.items()):
        title = f"mountctl {name}"
        lines += [title, "-" * len(title), "", *_literal(sp.format_help()), *_options(sp)]
    return "\n".join(lines)
