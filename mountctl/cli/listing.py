"""``mountctl list``: the registered analyses."""

from __future__ import annotations

from ..studies import registry

__all__ = ["add_arguments", "run"]

NAME = "list"
HELP = "list the registered analyses"


def add_arguments(parser) -> None:
    """The command takes no options.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The subcommand's parser.
    """


def run(args) -> int:
    """Print one line per analysis: its name and title.

    Parameters
    ----------
    args : argparse.Namespace
        Unused.

    Returns
    -------
    int
        0.
    """
    for a in registry.analyses():
        print(f"{a.name:24s} {a.title}")
    return 0
