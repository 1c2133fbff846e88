"""A Ctrl-C while the package and its numerics load ends the command as at any later moment:
the one line ``mountctl: interrupted`` on stderr, exit status 130, no traceback."""

from __future__ import annotations

import signal
import subprocess
import sys
import time

import pytest

DELAYS = (0.1, 0.3, 0.6)  # s after the start: the imports take a second or more

LAUNCHER = "import sys, mountctl_cli; sys.exit(mountctl_cli.main(['list']))"  # the console command


def _interrupted(argv, delay: float):
    """SIGINT ``delay`` s after starting ``argv``; None when the signal missed the run (it had
    finished, or a library swallowed the KeyboardInterrupt and the run went on to the end)."""
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(delay)
    if proc.poll() is not None:
        proc.communicate()
        return None
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    if proc.returncode == 0 and "rubber_fe" in out:
        return None
    return proc.returncode, out, err


@pytest.mark.parametrize(
    "argv",
    [
        pytest.param([sys.executable, "-c", LAUNCHER], id="console-command"),
        pytest.param([sys.executable, "-m", "mountctl", "list"], id="python-m-mountctl"),
        pytest.param([sys.executable, "-m", "mountctl.cli", "list"], id="python-m-mountctl.cli"),
    ],
)  # fmt: skip
def test_ctrl_c_during_the_imports_is_one_line_and_status_130(argv):
    trials = [t for t in (_interrupted(argv, d) for d in DELAYS) if t is not None]
    assert trials, "the signal missed every run: nothing was interrupted"
    for status, out, err in trials:
        assert (status, out, err) == (130, "", "mountctl: interrupted\n")
