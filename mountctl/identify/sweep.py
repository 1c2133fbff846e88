"""Sweeps of a function over many designs on any :class:`concurrent.futures.Executor`.

The designs are cut into chunks, one task each, so that the executor's per-task overhead
(measured with an empty task before the sweep) stays below a tenth of the work (the first
design is timed in this process). With ``path``, every finished chunk is appended to a
JSON-lines journal, one row per design keyed by its index and a hash of the design; a sweep
started again with the same ``path`` skips the rows already there. A design whose function
raises becomes a row with the error message. Serial by default; a ``ProcessPoolExecutor``,
or a dask.distributed ``Client``'s ``client.get_executor()``, run the same script on a laptop
or a cluster (dask is imported only by whoever creates the client).
"""

from __future__ import annotations

import concurrent.futures as cf
import hashlib
import json
import math
import sys
import time
from pathlib import Path

from .table import SweepTable, design_inputs

__all__ = ["MIN_TASK_SECONDS", "OVERHEAD_SHARE", "sweep"]

MIN_TASK_SECONDS = 0.1
"""Work per task aimed at when the designs allow at least eight chunks, s: the round trip of
an empty task understates the cost of many tasks in flight (scheduling, pickling, results)."""

OVERHEAD_SHARE = 0.1
"""Largest share of the work the per-task overhead may take when the chunk size is chosen."""


def design_key(design) -> str:
    """A stable 16-hex-digit hash of a design (its repr)."""
    return hashlib.sha256(repr(design).encode()).hexdigest()[:16]


def _run_chunk(function, items):
    """Run ``function`` over [(index, key, design)]; one row dict per design, errors caught."""
    rows = []
    for index, key, design in items:
        row = {"index": index, "key": key, "error": ""}
        try:
            out = function(design)
            row.update({str(k): float(v) for k, v in dict(out).items()})
        except Exception as exc:  # a failed design is a row, not a crashed sweep
            row["error"] = f"{type(exc).__name__}: {exc}"
        rows.append(row)
    return rows


def _noop():
    return None


class _Serial(cf.Executor):
    def submit(self, fn, /, *args, **kwargs):
        fut = cf.Future()
        try:
            fut.set_result(fn(*args, **kwargs))
        except BaseException as exc:  # pragma: no cover - _run_chunk catches
            fut.set_exception(exc)
        return fut


def _task_overhead(executor, repeats: int = 4) -> float:
    """Median round trip of an empty task through ``executor``, s."""
    executor.submit(_noop).result()  # warm up (worker start, imports)
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        executor.submit(_noop).result()
        times.append(time.perf_counter() - t)
    return sorted(times)[len(times) // 2]


def _journal(path):
    done = {}
    if path is None or not Path(path).exists():
        return done
    for line in Path(path).read_text(encoding="utf-8").splitlines():
        if line.strip():
            row = json.loads(line)
            done[(int(row["index"]), row["key"])] = row
    return done


class _Progress:
    def __init__(self, total: int, progress):
        self.total, self.done, self.start = total, 0, time.perf_counter()
        self.bar = progress is None and sys.stderr.isatty()
        self.log = progress if callable(progress) else None

    def update(self, n: int):
        self.done += n
        elapsed = time.perf_counter() - self.start
        if self.log is not None:
            self.log(self.done, self.total, elapsed)
        if self.bar:
            width = 30
            full = int(width * self.done / max(self.total, 1))
            sys.stderr.write(
                f"\r[{'#' * full}{' ' * (width - full)}] {self.done}/{self.total} designs "
                f"{elapsed:.1f} s"
            )
            if self.done >= self.total:
                sys.stderr.write("\n")
            sys.stderr.flush()


def sweep(function, designs, executor=None, *, path=None, chunk_size=None, progress=None):
    """Run ``function`` over ``designs``; one row per design in the order given.

    Parameters
    ----------
    function : callable
        ``function(design) -> mapping`` of named numbers; picklable for a process or
        cluster executor (a module-level function or a :func:`functools.partial` of one).
    designs : sequence
        The designs (e.g. ``HydraulicMount`` instances from :func:`grid`,
        :func:`latin_hypercube` or :func:`monte_carlo`, or dicts).
    executor : concurrent.futures.Executor, optional
        Where the chunks run: serial in this process by default; a ``ProcessPoolExecutor``;
        a dask ``client.get_executor()``.
    path : str or Path, optional
        JSON-lines journal: finished chunks are appended, and rows already in it (same index
        and design hash) are not run again.
    chunk_size : int, optional
        Designs per task; by default the smallest that keeps the measured per-task overhead
        below :data:`OVERHEAD_SHARE` of the work, and at least :data:`MIN_TASK_SECONDS` of
        work per task while that leaves eight chunks or more.
    progress : callable, False or None
        ``None``: a live bar on stderr when it is a terminal; ``False``: nothing; a callable
        ``progress(done, total, elapsed_s)`` called after each chunk.

    Returns
    -------
    SweepTable
        Columns ``index``, ``key``, the varying inputs, the outputs and ``error``;
        ``.chunk_size``, ``.task_overhead`` (s) and ``.design_time`` (s) say how it ran.

    Examples
    --------
    >>> from mountctl.identify import grid, sweep
    >>> designs = grid(None, {"x": (0.0, 1.0)}, 3)
    >>> table = sweep(lambda d: {"y": 2 * d["x"]}, designs, progress=False)
    >>> table["y"].tolist(), table["error"].tolist()
    ([0.0, 1.0, 2.0], ['', '', ''])
    """
    designs = list(designs)
    keys = [design_key(d) for d in designs]
    done = _journal(path)
    todo = [(i, k, d) for i, (k, d) in enumerate(zip(keys, designs, strict=True))]
    todo = [t for t in todo if (t[0], t[1]) not in done]
    executor = _Serial() if executor is None else executor
    overhead = design_time = 0.0
    rows = dict(((i, k), r) for (i, k), r in done.items())
    bar = _Progress(len(todo), progress)
    if todo and chunk_size is None:
        t = time.perf_counter()
        first = _run_chunk(function, todo[:1])
        design_time = time.perf_counter() - t
        _append(path, first)
        rows[(todo[0][0], todo[0][1])] = first[0]
        bar.update(1)
        todo = todo[1:]
        overhead = 0.0 if isinstance(executor, _Serial) else _task_overhead(executor)
        work = max(design_time, 1e-9)
        need = math.ceil(overhead / (OVERHEAD_SHARE * work))
        floor = min(math.ceil(MIN_TASK_SECONDS / work), math.ceil(len(todo) / 8))
        chunk_size = max(1, min(max(need, floor), len(todo)))
    chunk_size = int(chunk_size or 1)
    if chunk_size < 1:
        raise ValueError(f"chunk_size must be >= 1, got {chunk_size!r}")
    chunks = [todo[j : j + chunk_size] for j in range(0, len(todo), chunk_size)]
    futures = [executor.submit(_run_chunk, function, c) for c in chunks]
    for fut in cf.as_completed(futures):
        got = fut.result()
        _append(path, got)
        for r in got:
            rows[(r["index"], r["key"])] = r
        bar.update(len(got))
    ordered = [rows[(i, k)] for i, k in enumerate(keys)]
    return SweepTable.from_rows(
        ordered,
        design_inputs(designs),
        chunk_size=chunk_size,
        task_overhead=overhead,
        design_time=design_time,
    )


def _append(path, rows) -> None:
    if path is None or not rows:
        return
    with Path(path).open("a", encoding="utf-8") as fh:
        for r in rows:
            fh.write(json.dumps(r) + "\n")
