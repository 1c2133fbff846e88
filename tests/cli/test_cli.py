"""The command line: a real ``reproduce`` run, one-line errors, Ctrl-C and a full disk.

The signal and full-disk tests (slow: a fresh interpreter each, figures rendered) run
``python -m mountctl reproduce`` into a copy of a complete run (the one the first test
checks) and assert that the folder still holds that run, byte for byte, with no build folder
left beside it. Their cheap versions, on prerendered figures in one forked interpreter, are
in ``test_reproduce_output.py``.
"""

import hashlib
import json
import os
import pathlib
import resource
import shutil
import signal
import subprocess
import sys
import time

import pytest

from mountctl import cli
from mountctl._version import __version__

ROOT = pathlib.Path(__file__).parents[2]


@pytest.fixture(scope="module")
def linear_run(tmp_path_factory):
    """A complete ``reproduce --quick --only linear_mount`` run, figures rendered."""
    out = tmp_path_factory.mktemp("linear") / "run"
    assert cli.main(["reproduce", "--out", str(out), "--quick", "--only", "linear_mount"]) == 0
    return out


def _files(folder):
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(folder.iterdir())}


def _copy(run, tmp_path):
    out = tmp_path / "out"
    shutil.copytree(run, out)
    return out, _files(out)


def _reproduce(out, *extra, **kw):
    argv = [sys.executable, "-m", "mountctl", "reproduce", "--quick", "--out", str(out)]
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.Popen(
        [*argv, *extra, "--quiet"], env=env, stderr=subprocess.PIPE, text=True, **kw
    )


def _interrupt_once_building(proc, out, delay=0.0, timeout=300):
    """SIGINT ``delay`` s after the run's build folder appears; the exit status and stderr."""
    t0 = time.monotonic()
    while not any(p.name.startswith(out.name + ".") for p in out.parent.iterdir()):
        assert proc.poll() is None, proc.communicate()[1]
        assert time.monotonic() - t0 < timeout
        time.sleep(0.01)
    time.sleep(delay)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=timeout)
    return proc.returncode, err


def _leftovers(out):
    return sorted(p.name for p in out.parent.iterdir() if p.name != out.name)


def test_reproduce_quick_linear(linear_run):
    s = json.loads((linear_run / "summary.json").read_text())
    assert s["mount"]["equivalent_fluid_mass_kg"] == pytest.approx(22.57, abs=0.01)
    assert s["mount"]["fluid_resonance_hz"] == pytest.approx(11.11, abs=0.01)
    assert s["mount"]["static_stiffness_n_per_m"] == 393e3
    assert s["mount"]["high_frequency_stiffness_n_per_m"] == 503e3
    assert (linear_run / "linear_dynamic_stiffness.png").stat().st_size > 1000
    assert "linear_dynamic_stiffness.png" in (linear_run / "report.md").read_text()


@pytest.mark.slow
def test_ctrl_c_during_a_study_is_one_line_exit_130_and_keeps_the_previous_run(
    linear_run, tmp_path
):
    out, before = _copy(linear_run, tmp_path)
    status, err = _interrupt_once_building(_reproduce(out, "--only", "linear_mount"), out)
    assert status == 130 and err.strip() == "mountctl: interrupted", err
    assert _files(out) == before and _leftovers(out) == []


@pytest.mark.slow
@pytest.mark.parametrize("delay", [0.5, 5.0, 20.0])
def test_ctrl_c_during_the_full_quick_run(tmp_path, delay):
    """Every study with its figures; interrupted early, mid-way and late: the folder holds
    no run at all, and no build folder is left."""
    out = tmp_path / "out"
    status, err = _interrupt_once_building(_reproduce(out), out, delay)
    if status == 0:  # the run finished first: then it is complete
        assert json.loads((out / "summary.json").read_text())["meta"]["failed"] is None
    else:
        assert status == 130 and err.strip() == "mountctl: interrupted", err
        assert not out.exists()
    assert _leftovers(out) == []


def _small_files():
    resource.setrlimit(resource.RLIMIT_FSIZE, (40_000, 40_000))  # below a rendered figure


@pytest.mark.slow
def test_a_full_disk_during_a_rendered_figure_keeps_the_previous_run(linear_run, tmp_path):
    out, before = _copy(linear_run, tmp_path)
    proc = _reproduce(out, "--only", "linear_mount", preexec_fn=_small_files)
    _, err = proc.communicate(timeout=600)
    assert proc.returncode == 1 and err.count("\n") == 1, err
    assert "study 'linear_mount' failed" in err and "File too large" in err
    assert "linear_dynamic_stiffness.png" in err
    assert _files(out) == before and _leftovers(out) == []


def test_bad_arguments_give_one_line_errors(tmp_path, capsys):
    with pytest.raises(SystemExit) as info:
        cli.main(["reproduce"])
    err = capsys.readouterr().err
    assert info.value.code != 0 and "Traceback" not in err and "--out" in err
    assert cli.main(["reproduce", "--out", str(tmp_path / "o"), "--only", "nosuch"]) == 1
    err = capsys.readouterr().err
    assert "Traceback" not in err and err.strip().count("\n") == 0 and "nosuch" in err


def test_help_lists_subcommands(capsys):
    with pytest.raises(SystemExit) as info:
        cli.main(["--help"])
    out = capsys.readouterr().out
    assert info.value.code == 0 and "reproduce" in out and "list" in out


def test_version_option_names_the_package_version(capsys):
    with pytest.raises(SystemExit) as info:
        cli.main(["--version"])
    assert info.value.code == 0
    assert capsys.readouterr().out.split() == ["mountctl", __version__]
