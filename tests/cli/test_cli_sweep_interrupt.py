"""``mountctl sweep`` stopped by Ctrl-C: exit 130, one line, the finished designs kept and resumed;
counts that are not whole numbers >= 1 are errors naming the option."""

import json
import os
import pathlib
import signal
import subprocess
import sys
import time

import pytest

from mountctl import cli

SPEC = pathlib.Path(__file__).parents[2] / "analyses" / "data" / "sweep_spec.toml"


@pytest.mark.parametrize("workers", [None, "2"])
def test_ctrl_c_exits_130_with_one_line_and_keeps_the_rows(tmp_path, workers):
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "mountctl.cli", "sweep", str(SPEC), "--out", str(out)]
    cmd += ["--n", "4000"] + (["--workers", workers] if workers else [])
    proc = subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True, start_new_session=True)
    reported = 0
    while reported < 60:
        line = proc.stderr.readline()
        assert line, "the sweep ended before it was interrupted"
        if line.startswith("mountctl sweep:") and "designs," in line:
            reported = int(line.split()[2].split("/")[0])
    t = time.monotonic()
    proc.send_signal(signal.SIGINT)
    try:
        _, err = proc.communicate(timeout=30)
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    lag = time.monotonic() - t
    lines = [
        x for x in err.splitlines() if not (x.startswith("mountctl sweep:") and "designs," in x)
    ]
    lines = [x for x in lines if not x.startswith("mountctl: warning:")]
    assert proc.returncode == 130 and len(lines) == 1 and "interrupted" in lines[0], err
    # the interpreter's exit and the pool's teardown included, on a loaded 2-core machine;
    # the sweep itself stops at once (tests/sweeps/test_sweep_kill.py)
    assert lag < 10.0
    rows = [json.loads(x) for x in (out / "journal.jsonl").read_text().splitlines()[1:]]
    assert len(rows) >= reported and len({r["index"] for r in rows}) == len(rows)
    assert not (out / "sweep.csv").exists()


@pytest.mark.parametrize(
    "option, value",
    [
        ("--workers", "0"),
        ("--chunk-size", "0"),
        ("--n", "0"),
        ("--n", "2.7"),
        ("--workers", "-1"),
        ("--chunk-size", "x"),
        ("--n", "1e3"),
    ],
)
def test_counts_must_be_whole_numbers_of_at_least_one(tmp_path, capsys, option, value):
    with pytest.raises(SystemExit) as exc:
        cli.main(["sweep", str(SPEC), "--out", str(tmp_path / "o"), option, value])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert option in err and repr(value) in err
    assert not (tmp_path / "o").exists()
