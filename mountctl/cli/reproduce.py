"""``mountctl reproduce``: run the paper's analyses and write figures, summary and report."""

from __future__ import annotations

import sys

from .. import registry

__all__ = ["add_arguments", "run"]

NAME = "reproduce"
HELP = "run every registered analysis of the paper; write figures, summary.json, report.md"
DESCRIPTION = (
    "Run the registered analyses of the paper and write PNG figures, summary.json (headline "
    "numbers) and report.md into --out."
)


def add_arguments(parser) -> None:
    """Add the command's options.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The subcommand's parser.
    """
    parser.add_argument("--out", required=True, help="output folder (created if missing)")
    parser.add_argument("--quick", action="store_true", help="coarse grids, for a fast check")
    parser.add_argument(
        "--only", nargs="+", metavar="NAME", help="run only these analyses (see `mountctl list`)"
    )


def run(args) -> int:
    """Run the analyses.

    Parameters
    ----------
    args : argparse.Namespace
        ``out``, ``quick`` and ``only``.

    Returns
    -------
    int
        0, or 1 on a bad analysis name or an unwritable folder.
    """
    try:
        registry.run_all(args.out, quick=args.quick, only=args.only)
    except (ValueError, OSError) as exc:
        print(f"mountctl: error: {exc}", file=sys.stderr)
        return 1
    return 0
