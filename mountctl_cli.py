"""The ``mountctl`` console command.

``mountctl --version`` (or ``-V``) is answered from the installed distribution's metadata,
without importing the package and its numerical dependencies (python-control, CasADi,
scikit-fem, matplotlib); every other command line goes to :func:`mountctl.cli.main`. A Ctrl-C
at any moment, the imports included, ends the command with the one line
``mountctl: interrupted`` and exit status 130.
"""

from __future__ import annotations

import sys
from importlib.metadata import version

__all__ = ["main"]


def main(argv=None) -> int:
    """Entry point of the ``mountctl`` console command.

    Parameters
    ----------
    argv : list of str, optional
        The arguments (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit status, as :func:`mountctl.cli.main`.
    """
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv in (["--version"], ["-V"]):
        print(f"mountctl {version('mountctl')}")
        return 0
    try:
        # the package, and with it the numerics, loads only for a command that needs it
        from mountctl.cli import main as run_command

        return run_command(argv)
    except KeyboardInterrupt:
        if "--debug" in argv:
            raise
        print("mountctl: interrupted", file=sys.stderr)
        return 130
