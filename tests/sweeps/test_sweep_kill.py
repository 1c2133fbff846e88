"""A sweep killed (SIGKILL) or interrupted (SIGINT) at several moments loses at most the chunks
in flight: the journal is strict JSON at every moment, it keeps every chunk reported finished,
and the resumed table equals an uninterrupted one. Serial, a process pool and dask (threads).
"""

import json
import math
import os
import pathlib
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from mountctl.sweeps import sweep

HERE = pathlib.Path(__file__).parent
sys.path.insert(0, str(HERE))
import _sweep_child  # noqa: E402

N = 120


def _strict(text):
    def refuse(name):
        raise ValueError(f"non-strict JSON constant {name}")

    return [json.loads(line, parse_constant=refuse) for line in text.splitlines()]


def _start(journal, kind, n=N):
    env = dict(os.environ, PYTHONPATH=str(HERE) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    return subprocess.Popen(
        [sys.executable, str(HERE / "_sweep_child.py"), str(journal), kind, str(n)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
        start_new_session=True,  # its own process group: the pool's workers go with it
    )


def _kill(proc):
    """SIGKILL the sweep's process; its workers follow (exit_with_parent); reap them all."""
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    t = time.monotonic()
    while time.monotonic() - t < 5.0:  # the pool's workers end by themselves
        try:
            os.killpg(proc.pid, 0)
        except ProcessLookupError:
            break
        time.sleep(0.05)
    else:
        raise AssertionError("the workers outlived the killed sweep by 5 s")
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    proc.communicate(timeout=30)


def _wait_for(proc, designs, timeout=60.0):
    """Read the child's lines until it reports ``designs`` finished; the count reported."""
    t = time.monotonic()
    while time.monotonic() - t < timeout:
        line = proc.stdout.readline()
        if not line:
            break
        if line.startswith("done") and int(line.split()[1]) >= designs:
            return int(line.split()[1])
    proc.kill()
    _, err = proc.communicate()
    raise AssertionError(f"the child did not reach {designs} designs: {err}")


def _reference():
    return sweep(_sweep_child.values, _sweep_child.designs(N), progress=False, chunk_size=4)


def _compare(table, reference):
    for col in ("index", "key", "error"):
        assert table[col].tolist() == reference[col].tolist()
    for col in ("y", "z", "w"):
        np.testing.assert_array_equal(table[col].to_numpy(), reference[col].to_numpy())


def _resume_and_compare(journal, reported):
    rows = _strict(journal.read_text())[1:]
    assert len(rows) >= reported  # every chunk reported finished is in the journal
    assert any(r["z"] == {"$float": "nan"} for r in rows) or len(rows) < 5
    calls = []

    def counted(design):
        calls.append(design["x"])
        return _sweep_child.values(design)

    counted.__module__, counted.__qualname__ = "_sweep_child", "slow"  # the same study
    table = sweep(counted, _sweep_child.designs(N), path=journal, progress=False, chunk_size=4)
    assert len(calls) == N - len(rows)  # only the missing designs ran again
    _compare(table, _reference())
    return len(rows)


@pytest.mark.parametrize("kind", ["serial", "pool"])
@pytest.mark.parametrize("at", [9, pytest.param(50, marks=pytest.mark.slow)])
def test_sigkill_loses_only_the_chunks_in_flight(tmp_path, kind, at):
    journal = tmp_path / "journal.jsonl"
    proc = _start(journal, kind)
    reported = _wait_for(proc, at)
    _kill(proc)
    kept = _resume_and_compare(journal, reported)
    assert kept <= N


@pytest.mark.parametrize("kind", ["serial", "pool"])
def test_sigint_stops_within_a_design_and_keeps_the_finished_rows(tmp_path, kind):
    journal = tmp_path / "journal.jsonl"
    proc = _start(journal, kind)
    reported = _wait_for(proc, 30)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=30)
    assert proc.returncode == 130, err
    lag = float(out.split("interrupted")[1].split()[0])
    assert lag < 0.5  # the sweep returned to its caller at once (a design takes 0.02 s)
    _resume_and_compare(journal, reported)


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["serial", "pool", "dask"])
@pytest.mark.parametrize("at", [1, 5, 33, 77, 110])
def test_sigkill_matrix(tmp_path, kind, at):
    pytest.importorskip("distributed") if kind == "dask" else None
    journal = tmp_path / "journal.jsonl"
    proc = _start(journal, kind)
    reported = _wait_for(proc, at)
    _kill(proc)
    _resume_and_compare(journal, reported)


def test_dask_sweep_killed_resumes(tmp_path):
    pytest.importorskip("distributed")
    journal = tmp_path / "journal.jsonl"
    proc = _start(journal, "dask")
    reported = _wait_for(proc, 20)
    _kill(proc)
    _resume_and_compare(journal, reported)


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["serial", "pool", "dask"])
def test_sigint_matrix(tmp_path, kind):
    pytest.importorskip("distributed") if kind == "dask" else None
    journal = tmp_path / "journal.jsonl"
    proc = _start(journal, kind)
    reported = _wait_for(proc, 40)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=30)
    assert proc.returncode == 130, err
    assert float(out.split("interrupted")[1].split()[0]) < 1.0
    _resume_and_compare(journal, reported)


def test_the_journal_is_strict_json_and_reads_non_finite_numbers_back(tmp_path):
    journal = tmp_path / "j.jsonl"
    table = sweep(_sweep_child.slow, _sweep_child.designs(6), path=journal, progress=False)
    rows = _strict(journal.read_text())[1:]
    assert rows[0]["z"] == {"$float": "nan"} and rows[0]["w"] == {"$float": "inf"}
    again = sweep(_sweep_child.slow, _sweep_child.designs(6), path=journal, progress=False)
    assert math.isnan(again["z"][0]) and again["w"][0] == math.inf
    _compare(again, table)


def test_a_serial_sweep_journals_each_chunk_as_it_finishes(tmp_path):
    journal = tmp_path / "j.jsonl"
    seen = []

    def progress(done, total, elapsed):
        seen.append((done, len(journal.read_text().splitlines()) - 1))

    sweep(
        _sweep_child.slow, _sweep_child.designs(12), path=journal, chunk_size=3, progress=progress
    )
    assert seen == [(3, 3), (6, 6), (9, 9), (12, 12)]
