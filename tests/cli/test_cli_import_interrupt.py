"""A Ctrl-C while the package and its numerics load ends the command as at any later moment:
the one line ``mountctl: interrupted`` on stderr, exit status 130, no traceback."""

from __future__ import annotations

import signal
import subprocess
import sys
import threading
import time

import pytest

DELAYS = (0.0, 0.1, 0.25)  # s after numpy has loaded: python-control, scipy, CasADi still load
LAUNCHER = "import sys, mountctl_cli; sys.exit(mountctl_cli.main(['list']))"  # the console command
TIMING = "import time:"  # the lines of ``-X importtime`` on stderr, one per finished import


def _interrupted(argv, delay: float):
    """SIGINT ``delay`` s after numpy has been imported by the run of ``argv`` (so the signal
    lands in the package's imports, never in the interpreter's own start-up, however loaded
    the machine); None when the signal missed the run (it had finished, or a library
    swallowed the KeyboardInterrupt and the run went on to the end)."""
    argv = [argv[0], "-X", "importtime", *argv[1:]]
    with subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) as proc:
        lines, loaded = [], threading.Event()

        def read():
            for line in proc.stderr:
                lines.append(line)
                if line.startswith(TIMING) and line.rsplit("|", 1)[-1].strip() == "numpy":
                    loaded.set()
            loaded.set()  # the run ended before numpy loaded

        reader = threading.Thread(target=read, daemon=True)
        reader.start()
        loaded.wait(timeout=60)
        time.sleep(delay)
        missed = proc.poll() is not None
        if not missed:
            proc.send_signal(signal.SIGINT)
        out = proc.stdout.read()
        proc.wait(timeout=60)
        reader.join(timeout=10)
    if missed or (proc.returncode == 0 and "rubber_fe" in out):
        return None
    return proc.returncode, out, "".join(x for x in lines if not x.startswith(TIMING))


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
