"""The ``mountctl`` command line.

Each subcommand is a module of this package that defines ``NAME``, ``HELP`` (optionally
``DESCRIPTION`` and ``EPILOG``), ``add_arguments(parser)`` and ``run(args) -> int`` (the exit
status), listed in
:data:`COMMANDS`; the parser is assembled from that table. ``mountctl reproduce --out DIR
[--quick] [--only NAME...]`` runs the registered analyses (:mod:`mountctl.studies.registry`),
``mountctl list`` lists them.

Errors end the command with one line on stderr: exit status 1 for an error, 130 for Ctrl-C;
``--debug`` (before or after the command) shows the traceback instead.

>>> main(["list"])  # doctest: +ELLIPSIS
rubber_fe                Main rubber by finite elements (Tables 1-2, Figs. 2-3)
...
0
"""

from __future__ import annotations

import argparse
import sys
import warnings

from .._version import __version__
from . import engine, fit, listing, reproduce, stiffness, sweep, tune
from ._options import Parser

__all__ = ["COMMANDS", "commands", "main"]

#: The subcommand modules of the command line, in name order.
COMMANDS = (engine, fit, listing, reproduce, stiffness, sweep, tune)


def commands() -> list:
    """The subcommand modules of the command line, in name order.

    Returns
    -------
    list of module
        Each with ``NAME``, ``HELP``, ``add_arguments`` and ``run``.
    """
    return sorted(COMMANDS, key=lambda m: m.NAME)


def _parser(mods) -> argparse.ArgumentParser:
    p = Parser(
        prog="mountctl",
        description="Dynamic analysis of rubber and hydraulic engine mounts (Yim, Choi, Lee).",
    )
    p.add_argument("-V", "--version", action="version", version=f"mountctl {__version__}")
    p.add_argument("--debug", action="store_true", help="show the traceback of an error")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    for mod in mods:
        sp = sub.add_parser(
            mod.NAME,
            help=mod.HELP,
            description=getattr(mod, "DESCRIPTION", mod.HELP),
            epilog=getattr(mod, "EPILOG", None),
            formatter_class=argparse.RawDescriptionHelpFormatter,
        )
        mod.add_arguments(sp)
        sp.add_argument(
            "--debug", action="store_true", default=argparse.SUPPRESS, help=argparse.SUPPRESS
        )
        sp.set_defaults(_run=mod.run)
    return p


def main(argv=None) -> int:
    """Entry point of the command line.

    Parameters
    ----------
    argv : list of str, optional
        The arguments (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit status: 0 on success, 1 on an error, 2 without a command (or on a bad option),
        130 on Ctrl-C.
    """
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = _parser(commands())
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 2
    try:
        with warnings.catch_warnings():
            if not args.debug:
                warnings.showwarning = _show_warning
            return args._run(args)
    except KeyboardInterrupt:
        if args.debug:
            raise
        end_bar = "\n" if sys.stderr.isatty() else ""  # after a live progress line
        print(f"{end_bar}mountctl: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:
        if args.debug:
            raise
        print(f"mountctl: error: {_one_line(exc)}", file=sys.stderr)
        return 1


def _show_warning(message, category, filename, lineno, file=None, line=None):
    """A warning as one line on stderr, without the source line (``--debug`` shows both)."""
    print(f"mountctl: warning: {' '.join(str(message).split())}", file=sys.stderr)


def _one_line(exc: BaseException) -> str:
    """The error as one line; the type is shown unless it is a ValueError or OSError."""
    text = " ".join(str(exc).split())
    if text and (isinstance(exc, ValueError | OSError) or hasattr(exc, "study")):
        return text
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
