"""Sweep journals belong to one study: a journal written by another function (or other
arguments of a partial) is refused, not resumed with rows the new function never computed;
a worker process that dies stops the sweep with the finished rows kept, and it resumes."""

import concurrent.futures as cf
import functools
import json
import math
import multiprocessing
import os
import re
import subprocess
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool

import numpy as np
import pytest

from mountctl.mount.presets import yim2002_mount
from mountctl.sweeps import grid, loss_peak, sweep
from mountctl.sweeps.run import study_fingerprint

CALLS = []
DIE_FROM = math.inf  # designs with x >= DIE_FROM kill their worker process


def _square(design):
    CALLS.append(design["x"])
    return {"y": design["x"] ** 2}


def _cube(design):
    return {"y": design["x"] ** 3}


def _power(design, p=2.0):
    CALLS.append(design["x"])
    return {"y": design["x"] ** p}


def _dies(design):
    """Like a native segfault in the swept function: the process ends with no exception."""
    CALLS.append(design["x"])
    if design["x"] >= DIE_FROM:
        time.sleep(1.0)  # the finished chunks reach the parent before the pool breaks
        os._exit(3)
    return {"y": design["x"] ** 2}


def _exit_now(design):
    os._exit(3)


def _rows(journal):
    return [json.loads(line) for line in journal.read_text().splitlines()[1:]]


class _Opaque:
    """A default repr with a memory address: the fingerprint must read its fields instead."""

    def __init__(self, scale):
        self.scale = scale


def test_fingerprint_names_the_function_and_the_partial_arguments():
    fp = study_fingerprint
    assert fp(_square) == fp(_square) and fp(_square) != fp(_cube)
    assert fp(functools.partial(_power, p=2.0)) != fp(functools.partial(_power, p=3.0))
    assert fp(functools.partial(_power, p=2.0)) != fp(functools.partial(_power, 2.0))
    assert fp(functools.partial(_power, p=2.0)) != fp(_power)
    kw = {"amplitude": 1e-3, "points": 9}
    swapped = dict(reversed(list(kw.items())))
    assert fp(functools.partial(loss_peak, **kw)) == fp(functools.partial(loss_peak, **swapped))
    assert fp(functools.partial(_power, p=_Opaque(2))) == fp(
        functools.partial(_power, p=_Opaque(2))
    )
    assert fp(functools.partial(_power, p=_Opaque(2))) != fp(
        functools.partial(_power, p=_Opaque(3))
    )
    assert fp(functools.partial(_power, p=np.arange(3.0))) != fp(
        functools.partial(_power, p=np.arange(1.0, 4.0))
    )
    assert fp(_square, "spec a") != fp(_square, "spec b") != fp(_square)
    with pytest.raises(ValueError, match="study must be a str"):
        fp(_square, 3)


class _Slotted:
    """A callable object with slots and no __dict__: its slot values are its state."""

    __slots__ = ("scale",)

    def __init__(self, scale):
        self.scale = scale

    def __call__(self, design):
        return {"y": self.scale * design["x"]}


def test_fingerprint_reads_slots_numpy_scalars_and_object_arrays_by_value():
    fp = study_fingerprint
    assert fp(_Slotted(1.0)) == fp(_Slotted(1.0)) and fp(_Slotted(1.0)) != fp(_Slotted(2.0))
    # a NumPy scalar is the number it equals (its repr differs between NumPy versions)
    assert fp(functools.partial(_power, p=np.float64(2.0))) == fp(functools.partial(_power, p=2.0))
    objs = np.empty(2, object)
    objs[:] = ["a", _Opaque(2)]
    again = np.empty(2, object)
    again[:] = ["a", _Opaque(2)]
    assert fp(functools.partial(_power, p=objs)) == fp(functools.partial(_power, p=again))
    again[1] = _Opaque(3)
    assert fp(functools.partial(_power, p=objs)) != fp(functools.partial(_power, p=again))
    deep = 1.0
    for _ in range(40):
        deep = [deep]
    with pytest.raises(ValueError, match="deeper than 32 levels"):
        fp(functools.partial(_power, p=deep))


def test_fingerprint_is_the_same_in_another_interpreter():
    code = (
        "import functools; from mountctl.sweeps import loss_peak; "
        "from mountctl.sweeps.run import study_fingerprint as fp; "
        "print(fp(functools.partial(loss_peak, amplitude=2e-3, freq=(4, 16), points=25), 's'))"
    )
    env = {**os.environ, "PYTHONHASHSEED": "12345"}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    here = study_fingerprint(
        functools.partial(loss_peak, points=25, freq=(4, 16), amplitude=2e-3), "s"
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == here


def test_journal_of_another_study_is_refused(tmp_path):
    journal = tmp_path / "j.jsonl"
    designs = grid(None, {"x": (0.0, 3.0)}, 4)
    first = sweep(functools.partial(_power, p=2.0), designs, path=journal, progress=False)
    before = journal.read_text()
    with pytest.raises(ValueError, match="another study") as info:
        sweep(functools.partial(_power, p=3.0), designs, path=journal, progress=False)
    msg = str(info.value)
    assert str(journal) in msg and "new path or delete it" in msg and "p=3.0" in msg
    assert journal.read_text() == before  # nothing appended
    with pytest.raises(ValueError, match="another study"):
        sweep(_cube, designs, path=journal, progress=False)
    with pytest.raises(ValueError, match="another study"):
        sweep(functools.partial(_power, p=2.0), designs, path=journal, study="x", progress=False)
    # the same study resumes: nothing is computed again, and the rows are the journal's
    CALLS.clear()
    again = sweep(functools.partial(_power, p=2.0), designs, path=journal, progress=False)
    assert CALLS == [] and journal.read_text() == before
    np.testing.assert_array_equal(again["y"], first["y"])
    # a new path computes the new study: x**3 of 0, 1, 2, 3
    cubes = sweep(functools.partial(_power, p=3.0), designs, path=tmp_path / "k", progress=False)
    np.testing.assert_array_equal(cubes["y"], [0.0, 1.0, 8.0, 27.0])


def test_loss_peak_at_another_amplitude_is_not_resumed_from_the_linear_journal(tmp_path):
    journal = tmp_path / "peaks.jsonl"
    designs = grid(yim2002_mount(), {"track_length": (0.1, 0.14)}, 3)
    linear = functools.partial(loss_peak, amplitude=None, freq=(4, 16), points=25)
    sweep(linear, designs, path=journal, progress=False)
    two_mm = functools.partial(loss_peak, amplitude=2e-3, freq=(4, 16), points=25)
    with pytest.raises(ValueError, match=r"amplitude=0\.002.*new path or delete it"):
        sweep(two_mm, designs, path=journal, progress=False)


def test_journal_without_a_fingerprint_is_refused(tmp_path):
    journal = tmp_path / "old.jsonl"
    row = {"index": 0, "key": "0123456789abcdef", "error": "", "y": 0.0}
    journal.write_text(json.dumps(row) + "\n")
    with pytest.raises(ValueError, match=r"no study fingerprint.*new path or delete it"):
        sweep(_square, [{"x": 0.0}], path=journal, progress=False)
    empty = tmp_path / "empty.jsonl"
    empty.write_text("\n")  # an empty journal is a new one
    CALLS.clear()
    table = sweep(_square, [{"x": 3.0}], path=empty, progress=False)
    assert table["y"].tolist() == [9.0] and CALLS == [3.0]
    assert json.loads(empty.read_text().splitlines()[1])["study"] == study_fingerprint(_square)


def test_a_dead_worker_stops_the_sweep_and_the_finished_rows_resume(tmp_path, monkeypatch):
    journal = tmp_path / "j.jsonl"
    designs = grid(None, {"x": (0.0, 7.0)}, 8)
    monkeypatch.setattr(sys.modules[__name__], "DIE_FROM", 5.0)  # forked workers see it
    with (
        ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("fork")) as pool,
        pytest.raises(RuntimeError, match="a worker process died") as info,
    ):
        sweep(_dies, designs, pool, path=journal, chunk_size=1, progress=False)
    assert isinstance(info.value.__cause__, BrokenProcessPool)
    msg = str(info.value)
    assert str(journal) in msg and "resumes" in msg
    finished = int(re.search(r"(\d+) of 8 designs are finished", msg).group(1))
    kept = _rows(journal)
    done = sorted(r["index"] for r in kept)  # those that reached the parent before the break
    assert set(done) <= {0, 1, 2, 3, 4} and finished == len(kept)
    assert all(r["y"] == r["index"] ** 2 and r["error"] == "" for r in kept)
    # the crash is gone (a healthy run of the same function): only the others are computed
    monkeypatch.setattr(sys.modules[__name__], "DIE_FROM", math.inf)
    CALLS.clear()
    table = sweep(_dies, designs, path=journal, chunk_size=1, progress=False)
    assert sorted(CALLS) == [float(i) for i in range(8) if i not in done]
    np.testing.assert_array_equal(table["y"], [x**2 for x in range(8)])
    assert not (table["error"] != "").any()


def test_a_dead_worker_without_a_journal_says_nothing_is_kept():
    designs = grid(None, {"x": (0.0, 1.0)}, 2)
    mp = multiprocessing.get_context("fork")
    with (
        ProcessPoolExecutor(1, mp_context=mp) as pool,
        pytest.raises(RuntimeError, match=r"0 of 2 designs .* not kept \(no path given\)"),
    ):
        sweep(_exit_now, designs, pool, chunk_size=1, progress=False)


def test_a_write_cut_short_is_dropped_and_a_bad_line_is_named(tmp_path):
    journal = tmp_path / "j.jsonl"
    designs = grid(None, {"x": (0.0, 3.0)}, 4)
    sweep(_square, designs, path=journal, progress=False)
    lines = journal.read_text().splitlines()
    # the process killed while it appended the last row: half a line, no newline
    journal.write_text("\n".join(lines[:-1]) + "\n" + lines[-1][:15])
    cut = float(json.loads(lines[-1])["index"])  # design x = index on this grid
    CALLS.clear()
    table = sweep(_square, designs, path=journal, progress=False)
    assert CALLS == [cut]  # only the row cut short is computed again
    np.testing.assert_array_equal(table["y"], [0.0, 1.0, 4.0, 9.0])
    assert all(json.loads(line) for line in journal.read_text().splitlines())
    # two sweeps that started the journal at once: the same header twice is fine
    text = journal.read_text().splitlines()
    journal.write_text("\n".join([text[0], text[0], *text[1:]]) + "\n")
    CALLS.clear()
    sweep(_square, designs, path=journal, progress=False)
    assert CALLS == []
    # a damaged line inside the journal is named, not a bare JSON error
    journal.write_text("\n".join([text[0], "{not json", *text[1:]]) + "\n")
    with pytest.raises(ValueError, match=r"j.jsonl, line 2: not JSON"):
        sweep(_square, designs, path=journal, progress=False)


class KilledWorker(Exception):
    """Named as dask's: a task that kept killing the workers that ran it."""


class _DaskLike(cf.Executor):
    """An executor whose second task fails as a dask task that killed its workers."""

    def __init__(self):
        self.n = 0

    def submit(self, fn, *args, **kwargs):
        fut = cf.Future()
        self.n += 1
        if self.n == 2:
            fut.set_exception(KilledWorker("('chunk-2', <WorkerState ...>)"))
        else:
            fut.set_result(fn(*args, **kwargs))
        return fut


def test_a_killed_dask_worker_is_a_dead_worker_with_the_rows_kept(tmp_path):
    journal = tmp_path / "j.jsonl"
    designs = grid(None, {"x": (0.0, 3.0)}, 4)
    with pytest.raises(RuntimeError, match="a worker process died") as info:
        sweep(_square, designs, _DaskLike(), path=journal, chunk_size=1, progress=False)
    assert type(info.value.__cause__).__name__ == "KilledWorker"
    kept = sorted(r["index"] for r in _rows(journal))
    assert 1 not in kept and len(kept) == 3 and "3 of 4 designs" in str(info.value)
