"""``mountctl reproduce``: run the paper's analyses and write figures, summary and report."""

from __future__ import annotations

from ..studies import registry

__all__ = ["add_arguments", "run"]

NAME = "reproduce"
HELP = "run every registered analysis of the paper; write figures, summary.json, report.md"
DESCRIPTION = (
    "Run the registered analyses of the paper and write PNG figures, summary.json (headline "
    "numbers, and a meta object: versions, date, wall time) and report.md into --out.\n\n"
    "The run is built next to --out and replaces it in one step when complete, so an "
    "interrupted run leaves the previous one intact; --only carries the other studies over "
    "from the previous run; a study that fails keeps its previous figures and numbers whole. "
    "Runs on one --out wait for each other (a lock file beside it); a symbolic link --out "
    "is resolved. One line per finished study and a closing line go to stderr "
    "(--quiet silences them); on a terminal a live progress line shows the running study."
)


def add_arguments(parser) -> None:
    """Add the command's options.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The subcommand's parser.
    """
    parser.add_argument(
        "--out", required=True, help="output folder (created if missing, replaced atomically)"
    )
    parser.add_argument("--quick", action="store_true", help="coarse grids, for a fast check")
    parser.add_argument(
        "--only",
        nargs="+",
        metavar="NAME",
        help="run only these analyses (see `mountctl list`); the others are carried over",
    )
    parser.add_argument(
        "--force",
        action="store_true",
        help="replace --out even if it is a non-empty folder that is not a mountctl output",
    )
    parser.add_argument("--quiet", action="store_true", help="no progress or log lines")


def run(args) -> int:
    """Run the analyses.

    Parameters
    ----------
    args : argparse.Namespace
        ``out``, ``quick``, ``only``, ``force`` and ``quiet``.

    Returns
    -------
    int
        0; a bad analysis name, an unusable folder or a failed study raises
        (:func:`mountctl.cli.main` tells it in one line naming it, the traceback with
        ``--debug``).
    """
    registry.run_all(
        args.out,
        quick=args.quick,
        only=args.only,
        progress=False if args.quiet else None,
        verbose=not args.quiet,
        force=args.force,
    )
    return 0
