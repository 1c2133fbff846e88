"""The ``mountctl`` console command.

``mountctl --version`` (or ``-V``) is answered from the installed distribution's metadata,
without importing the package and its numerical dependencies (python-control, CasADi,
scikit-fem, matplotlib); every other command line goes to :func:`mountctl.cli.main`. A Ctrl-C
at any moment, the imports included, ends the command with the one line
``mountctl: interrupted`` and exit status 130.
"""

from __future__ import annotations

import contextlib
import signal
import sys
import threading
from importlib.metadata import version

__all__ = ["deferred_interrupt", "main"]


@contextlib.contextmanager
def deferred_interrupt():
    """Hold a Ctrl-C (SIGINT) that comes while the block runs until it ends.

    A KeyboardInterrupt raised inside a native library's loading can abort the interpreter
    (SIGABRT) instead of unwinding; the command's imports run under this instead, and the
    caller ends the command with its one line when the block is over. A second Ctrl-C raises
    KeyboardInterrupt at once. Outside the main thread (where signal handlers cannot be set)
    nothing is held.

    Yields
    ------
    list
        The signals held (empty when none came).
    """
    held = []
    if threading.current_thread() is not threading.main_thread():
        yield held
        return

    def hold(signum, frame):
        held.append(signum)
        if len(held) > 1:
            raise KeyboardInterrupt

    previous = signal.signal(signal.SIGINT, hold)
    try:
        yield held
    finally:
        signal.signal(signal.SIGINT, previous)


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
        with deferred_interrupt() as held:
            from mountctl.cli import main as run_command
        if held:
            raise KeyboardInterrupt
        return run_command(argv)
    except KeyboardInterrupt:
        if "--debug" in argv:
            raise
        print("mountctl: interrupted", file=sys.stderr)
        return 130
