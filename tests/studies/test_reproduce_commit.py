"""``reproduce`` commits each study all or nothing: a study that fails half-way leaves its
previous figures and numbers whole; the fallback without an atomic exchange never loses a
complete run; a symbolic link ``--out`` is resolved; concurrent runs are serialised; Ctrl-C
during the imports is one line and exit 130."""

import json
import pathlib
import signal
import subprocess
import sys
import textwrap
import time

import matplotlib.pyplot as plt
import pytest

from mountctl.studies import registry, rundir

HERE = pathlib.Path(__file__).parent
ROOT = HERE.parents[1]

STUDIES = """
import sys, time, matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
from mountctl.studies import registry, rundir

def study(name, value, pause=0.0):
    def run(ctx):
        time.sleep(pause)
        fig = plt.figure(figsize=(1, 1))
        ctx.publish({name + ".value": value}, {name + ".png": fig}, ["x"])
    return registry.Analysis(name=name, title="Study " + name, run=run, order=1000)
"""


def _study(name, value, *, half=False, color="k"):
    def run(ctx):
        fig = plt.figure(figsize=(1, 1))
        fig.patch.set_facecolor(color)
        if half:  # one figure saved, then the disk is full
            ctx.savefig(fig, f"{name}.png", "one")
            raise OSError(28, "No space left on device")
        ctx.publish({f"{name}.value": value}, {f"{name}.png": fig}, [f"![{name}]({name}.png)"])

    return registry.Analysis(name=name, title=f"Study {name}", run=run, order=1000)


def _read(out):
    return json.loads((out / "summary.json").read_text())


def test_a_study_failing_half_way_leaves_its_previous_run_whole(tmp_path, monkeypatch):
    out = tmp_path / "out"
    monkeypatch.setitem(registry._REGISTRY, "fa", _study("fa", 1.0))
    monkeypatch.setitem(registry._REGISTRY, "fb", _study("fb", 2.0))
    registry.run_all(out, only=["fa", "fb"], progress=False)
    old_fb = (out / "fb.png").read_bytes()
    monkeypatch.setitem(registry._REGISTRY, "fa", _study("fa", 5.0, color="r"))
    monkeypatch.setitem(registry._REGISTRY, "fb", _study("fb", 9.0, half=True, color="b"))
    with pytest.raises(registry.StudyError, match=r"'fb'.*No space left"):
        registry.run_all(out, only=["fa", "fb"], progress=False)
    s = _read(out)
    assert s["fa"]["value"] == 5.0 and s["fb"]["value"] == 2.0  # fb: the previous numbers
    assert (out / "fb.png").read_bytes() == old_fb  # and the previous figure, not the new one
    assert s["meta"]["studies"]["fb"]["carried_over"] is True
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]
    assert not any(p.name.startswith(".stage") for p in out.iterdir())


def test_the_fallback_without_an_exchange_commits(tmp_path, monkeypatch):
    monkeypatch.setattr(rundir, "_EXCHANGE", None)
    out = tmp_path / "out"
    monkeypatch.setitem(registry._REGISTRY, "fa", _study("fa", 1.0))
    registry.run_all(out, only=["fa"], progress=False)
    monkeypatch.setitem(registry._REGISTRY, "fa", _study("fa", 2.0))
    registry.run_all(out, only=["fa"], progress=False)
    assert _read(out)["fa"]["value"] == 2.0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


@pytest.mark.parametrize("rename", [1] + [pytest.param(k, marks=pytest.mark.slow) for k in (2, 3)])
def test_a_kill_inside_the_fallback_never_loses_the_complete_run(tmp_path, rename):
    """Killed after the first, second or third rename of the fallback's switch: the next run
    finds a complete run at --out (restored first), then commits its own."""
    out = tmp_path / "out"
    child = STUDIES + textwrap.dedent(f"""
        import os
        registry._REGISTRY["fa"] = study("fa", float(sys.argv[2]))
        if sys.argv[3] == "kill":
            rundir._EXCHANGE = None
            real, calls = os.rename, []
            def rename(a, b):
                real(a, b)
                calls.append(a)
                if len(calls) == {rename}:
                    os.kill(os.getpid(), 9)
            os.rename = rename
        registry.run_all(sys.argv[1], only=["fa"], progress=False)
        """)
    run = [sys.executable, "-c", child, str(out)]
    with pytest.MonkeyPatch.context() as mp:  # the first run in this process: the same study
        mp.setitem(registry._REGISTRY, "fa", _study("fa", 1.0))
        registry.run_all(out, only=["fa"], progress=False)
    killed = subprocess.run([*run, "2.0", "kill"], capture_output=True)
    assert killed.returncode == -9
    if rename == 1:
        assert not out.exists()  # the window: the next run restores the newest complete run
    rundir.recover(out)
    assert _read(out)["fa"]["value"] == 2.0  # the complete new build was kept and restored
    assert subprocess.run([*run, "3.0", "ok"], capture_output=True).returncode == 0
    assert _read(out)["fa"]["value"] == 3.0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_a_symlinked_out_is_resolved(tmp_path, monkeypatch):
    real = tmp_path / "real"
    link = tmp_path / "link"
    link.symlink_to(real, target_is_directory=True)
    monkeypatch.setitem(registry._REGISTRY, "fa", _study("fa", 1.0))
    registry.run_all(link, only=["fa"], progress=False)
    registry.run_all(link, only=["fa"], progress=False)
    assert link.is_symlink() and _read(real)["fa"]["value"] == 1.0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link", "real"]


def test_concurrent_runs_on_one_out_are_serialised(tmp_path):
    out = tmp_path / "out"
    child = STUDIES + textwrap.dedent("""
        registry._REGISTRY["fa"] = study("fa", float(sys.argv[2]), pause=0.6)
        registry._REGISTRY["fb"] = study("fb", float(sys.argv[2]), pause=0.6)
        registry.run_all(sys.argv[1], only=sys.argv[3:], progress=False)
        """)
    procs = [
        subprocess.Popen([sys.executable, "-c", child, str(out), value, name])
        for value, name in (("1", "fa"), ("2", "fb"))
    ]
    assert [p.wait(timeout=60) for p in procs] == [0, 0]
    s = _read(out)
    assert s["fa"]["value"] == 1.0 and s["fb"]["value"] == 2.0  # no update lost
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


@pytest.mark.parametrize("delay", [0.15, 0.4])
def test_ctrl_c_during_the_imports_is_one_line_and_exit_130(tmp_path, delay):
    # the launcher is imported (it loads nothing of the package) before the signal's clock
    # starts, so the signal falls inside main(), while it imports the package
    code = (
        "import sys, mountctl_cli; print('ready', flush=True); "
        "sys.exit(mountctl_cli.main(sys.argv[1:]))"
    )
    cmd = [sys.executable, "-c", code, "reproduce", "--out", str(tmp_path / "o"), "--quick"]
    proc = subprocess.Popen(
        cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT
    )
    assert proc.stdout.readline().strip() == "ready"
    time.sleep(delay)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    if proc.returncode == -signal.SIGINT:  # pragma: no cover - before Python's handler
        pytest.skip("the signal came before the interpreter installed its handler")
    assert proc.returncode == 130 and err.strip() == "mountctl: interrupted", err
    assert not (tmp_path / "o").exists() or not any((tmp_path / "o").iterdir())
