"""The ``mountctl`` command line: ``mountctl reproduce --out DIR [--quick] [--only NAME...]``
runs the registered analyses (:mod:`mountctl.registry`), ``mountctl list`` lists them.

>>> main(["list"])  # doctest: +ELLIPSIS
rubber_fe                Main rubber by finite elements (Tables 1-2, Figs. 2-3)
...
0
"""

from __future__ import annotations

import argparse
import sys

from . import registry
from ._version import __version__

__all__ = ["main"]


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="mountctl",
        description="Dynamic analysis of rubber and hydraulic engine mounts (Yim, Choi, Lee).",
    )
    p.add_argument("--version", action="version", version=f"mountctl {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    r = sub.add_parser(
        "reproduce",
        help="run every registered analysis of the paper; write figures, summary.json, report.md",
        description="Run the registered analyses of the paper and write PNG figures, "
        "summary.json (headline numbers) and report.md into --out.",
    )
    r.add_argument("--out", required=True, help="output folder (created if missing)")
    r.add_argument("--quick", action="store_true", help="coarse grids, for a fast check")
    r.add_argument(
        "--only", nargs="+", metavar="NAME", help="run only these analyses (see `mountctl list`)"
    )
    sub.add_parser("list", help="list the registered analyses", description="List analyses.")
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
        Exit status: 0 on success, 1 on a bad analysis name or an unwritable folder, 2 without
        a command.
    """
    parser = _parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 2
    if args.command == "list":
        for a in registry.analyses():
            print(f"{a.name:24s} {a.title}")
        return 0
    try:
        registry.run_all(args.out, quick=args.quick, only=args.only)
    except (ValueError, OSError) as exc:
        print(f"mountctl: error: {exc}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
