"""Sweeps of a function over many designs on any :class:`concurrent.futures.Executor`.

The designs are cut into chunks, one task each, so that the executor's per-task overhead
(measured with an empty task before the sweep) stays below a tenth of the work (the first
design is timed in this process). With ``path``, every finished chunk is appended to a
JSON-lines journal as soon as it finishes (one write, flushed and ``fsync``-ed), one row per
design keyed by its index and a hash of the design; a sweep started again with the same
``path`` skips the rows already there, so a kill at any moment loses only the chunks in flight.
The journal is strict JSON: a non-finite number is written as ``{"$float": "nan"}`` (or
``"inf"``, ``"-inf"``) and read back as the float. Ctrl-C (``KeyboardInterrupt``) cancels the
chunks not started, does not wait for the executor, and is raised again once the finished rows
are in the journal. The journal's first line
records a fingerprint of the study (the function, and for a :func:`functools.partial` its
arguments, plus an optional ``study`` text such as a spec's content): a journal of another
study is refused rather than resumed with rows the new function did not compute. A design whose
function raises becomes a row with the error message; a worker process that dies stops the
sweep with a ``RuntimeError``, the finished rows kept in the journal. Serial by default; a
``ProcessPoolExecutor``, or a dask.distributed ``Client``'s ``client.get_executor()``, run the
same script on a laptop or a cluster (dask is imported only by whoever creates the client).
The result is a pandas DataFrame (:func:`~mountctl.sweeps.table.sweep_frame`).
"""

from __future__ import annotations

import concurrent.futures as cf
import dataclasses
import functools
import hashlib
import json
import math
import numbers
import os
import sys
import threading
import time
import types
from pathlib import Path

import numpy as np

from .._atomic import write_atomic
from .._fields import hints_silenced
from .table import design_inputs, sweep_frame

__all__ = [
    "MIN_TASK_SECONDS",
    "OVERHEAD_SHARE",
    "abandon",
    "exit_with_parent",
    "study_fingerprint",
    "sweep",
]

MIN_TASK_SECONDS = 0.1
"""Work per task aimed at when the designs allow at least eight chunks, s: the round trip of
an empty task understates the cost of many tasks in flight (scheduling, pickling, results)."""

OVERHEAD_SHARE = 0.1
"""Largest share of the work the per-task overhead may take when the chunk size is chosen."""


def design_key(design) -> str:
    """A stable 16-hex-digit hash of a design (its repr)."""
    return hashlib.sha256(repr(design).encode()).hexdigest()[:16]


def _name(obj) -> str:
    return f"{getattr(obj, '__module__', None)}.{getattr(obj, '__qualname__', type(obj).__name__)}"


def _canonical(obj, depth: int = 0):
    """A deterministic, repr-able stand-in for ``obj``: no memory addresses, sorted mappings."""
    if depth > 32:
        raise ValueError(
            f"the swept function's arguments nest deeper than 32 levels ({_name(type(obj))}): "
            "give sweep(study=...) a text that names the study"
        )
    d = depth + 1
    if isinstance(obj, np.generic) and obj.ndim == 0 and obj.dtype.kind in "biufc":
        obj = obj.item()  # a NumPy scalar as the Python number it equals (reprs vary by version)
    if obj is None or isinstance(obj, str | bytes | bool | int | float | complex):
        return repr(obj)
    if isinstance(obj, functools.partial):
        kw = sorted((str(k), _canonical(v, d)) for k, v in obj.keywords.items())
        return ("partial", _canonical(obj.func, d), [_canonical(a, d) for a in obj.args], kw)
    if isinstance(obj, types.MethodType):
        return ("method", _canonical(obj.__self__, d), _name(obj.__func__))
    if isinstance(obj, types.ModuleType):
        return ("module", obj.__name__)
    if isinstance(obj, type | types.FunctionType | types.BuiltinFunctionType):
        return _name(obj)
    if isinstance(obj, dict):
        return ("dict", sorted((repr(_canonical(k, d)), _canonical(v, d)) for k, v in obj.items()))
    if isinstance(obj, list | tuple):
        return (type(obj).__name__, [_canonical(v, d) for v in obj])
    if isinstance(obj, set | frozenset):
        return ("set", sorted(repr(_canonical(v, d)) for v in obj))
    if isinstance(obj, np.ndarray) and obj.dtype.hasobject:  # pointers: by the elements
        return ("objects", tuple(obj.shape), [_canonical(v, d) for v in obj.ravel().tolist()])
    if hasattr(obj, "dtype") and hasattr(obj, "shape") and hasattr(obj, "tobytes"):
        digest = hashlib.sha256(obj.tobytes()).hexdigest()
        return ("array", str(obj.dtype), tuple(obj.shape), digest)
    if dataclasses.is_dataclass(obj):
        fields = [(f.name, _canonical(getattr(obj, f.name), d)) for f in dataclasses.fields(obj)]
        return (_name(type(obj)), fields)
    if type(obj).__repr__ is object.__repr__:  # "<... at 0x...>" differs from run to run
        state = {n: getattr(obj, n) for n in _slots(type(obj)) if hasattr(obj, n)}
        state |= getattr(obj, "__dict__", {})
        return (_name(type(obj)), _canonical(state, d))
    return repr(obj)


def _slots(cls) -> list:
    """The ``__slots__`` names of a class and its bases (a lone name may be a string)."""
    names = []
    for c in cls.__mro__:
        slots = getattr(c, "__slots__", ())
        names += [slots] if isinstance(slots, str) else list(slots)
    return [n for n in names if n not in ("__dict__", "__weakref__")]


def _describe(function) -> str:
    """The function swept, readable (for the journal's header and its error messages)."""
    if isinstance(function, functools.partial):
        args = [repr(a) for a in function.args]
        args += [f"{k}={v!r}" for k, v in function.keywords.items()]
        text = f"{_describe(function.func)}({', '.join(['design', *args])})"
    else:
        text = _name(function)
    return text if len(text) <= 200 else text[:197] + "..."


def study_fingerprint(function, study=None) -> str:
    """The sha256 (64 hex digits) that a sweep's journal records for its study.

    Parameters
    ----------
    function : callable
        The function swept: its module and qualified name count, and for a
        :func:`functools.partial` its function, positional and keyword arguments (by value).
        The code of the function does not, nor what a closure or lambda captures: give
        ``study`` to tell such functions apart.
    study : str, optional
        More text that identifies the study (e.g. the content of a spec file).

    Returns
    -------
    str

    Examples
    --------
    >>> import functools, math
    >>> a = study_fingerprint(functools.partial(math.pow, 2.0))
    >>> a == study_fingerprint(functools.partial(math.pow, 2.0)), len(a)
    (True, 64)
    >>> a == study_fingerprint(functools.partial(math.pow, 3.0))
    False
    """
    if study is not None and not isinstance(study, str):
        raise ValueError(f"study must be a str, got {type(study).__name__}")
    text = repr((_canonical(function), study))
    return hashlib.sha256(text.encode()).hexdigest()


def _run_chunk(function, items, rows=None):
    """Run ``function`` over [(index, key, design)]; one row dict per design, errors caught.

    The rows are appended to ``rows`` when given, so that the caller keeps the designs that
    finished before an interrupt.
    """
    rows = [] if rows is None else rows
    for index, key, design in items:
        row = {"index": index, "key": key, "error": ""}
        try:
            with hints_silenced():  # the designs' values were hinted where they came from
                out = function(design)
            row.update({str(k): _output(k, v) for k, v in dict(out).items()})
        except Exception as exc:  # a failed design is a row, not a crashed sweep
            row["error"] = f"{type(exc).__name__}: {exc}"
        rows.append(row)
    return rows


def _output(name, value):
    """One output of a design: a str, an int (a bool as 0 or 1) or a float."""
    if isinstance(value, str):
        return value
    if isinstance(value, bool | np.bool_ | numbers.Integral):
        return int(value)
    try:
        return float(value)
    except (TypeError, ValueError):
        raise TypeError(f"output {name!r} must be a number or a str, got {value!r}") from None


_NON_FINITE = {"nan": math.nan, "inf": math.inf, "-inf": -math.inf}


def _encode(value):
    """A row value as strict JSON data: a non-finite float as ``{"$float": "nan"}``."""
    if isinstance(value, float) and not math.isfinite(value):
        return {"$float": "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")}
    return value


def _decode(value):
    """The inverse of :func:`_encode`."""
    if isinstance(value, dict) and set(value) == {"$float"} and value["$float"] in _NON_FINITE:
        return _NON_FINITE[value["$float"]]
    return value


def _line(row: dict) -> str:
    """One journal line of a row (strict JSON, non-finite numbers tagged)."""
    return json.dumps({k: _encode(v) for k, v in row.items()}, allow_nan=False) + "\n"


def _noop():
    return None


class _Serial(cf.Executor):
    """Runs each task when its result is asked for (the sweep runs serial chunks itself)."""

    def submit(self, fn, /, *args, **kwargs):
        fut = cf.Future()
        try:
            fut.set_result(fn(*args, **kwargs))
        except Exception as exc:  # pragma: no cover - _run_chunk catches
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


def _journal(path, fingerprint: str, function) -> dict:
    """The rows of the journal at ``path`` by (index, key); a new journal gets its header.

    A journal whose header records another fingerprint, or has none (written before sweeps
    recorded one), is refused with a ValueError: its rows may come from another function.
    """
    done = {}
    if path is None:
        return done
    path = Path(path)
    text = path.read_text(encoding="utf-8") if path.exists() else ""
    lines = [line for line in text.splitlines() if line.strip()]
    if text and not text.endswith("\n"):
        try:
            json.loads(lines[-1])
        except (json.JSONDecodeError, IndexError):  # a write cut short (a kill): drop it
            lines = lines[:-1]
        kept = "".join(line + "\n" for line in lines)
        write_atomic(path, lambda tmp: Path(tmp).write_text(kept, encoding="utf-8"))
    if not lines:
        header = {"study": fingerprint, "function": _describe(function)}
        _write_lines(path, [json.dumps(header) + "\n"])
        return done
    header = _record(lines[0], path, 1)
    if "study" not in header:
        raise ValueError(
            f"journal {path} records no study fingerprint (written before sweeps recorded "
            "one), so its rows cannot be told to come from this function; use a new path or "
            "delete it"
        )
    if header["study"] != fingerprint:
        raise ValueError(
            f"journal {path} was written by another study ({header.get('function', '?')}, "
            f"fingerprint {header['study'][:16]}; this sweep: {_describe(function)}, "
            f"fingerprint {fingerprint[:16]}); use a new path or delete it"
        )
    for number, line in enumerate(lines[1:], start=2):
        row = _record(line, path, number)
        if row.get("study") == fingerprint:
            continue  # a second header of the same study (two sweeps started it at once)
        if "index" not in row or "key" not in row:
            raise ValueError(f"journal {path}, line {number}: not a sweep row: {line[:80]!r}")
        done[(int(row["index"]), row["key"])] = {k: _decode(v) for k, v in row.items()}
    return done


def _record(line: str, path, number: int) -> dict:
    """One JSON record of a journal, or a ValueError naming the file and the line."""
    try:
        record = json.loads(line)
    except json.JSONDecodeError as exc:
        raise ValueError(f"journal {path}, line {number}: not JSON ({exc.msg})") from None
    if not isinstance(record, dict):
        raise ValueError(f"journal {path}, line {number}: not a record: {line[:80]!r}")
    return record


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


def sweep(
    function, designs, executor=None, *, path=None, chunk_size=None, progress=None, study=None
):
    """Run ``function`` over ``designs``; one row per design in the order given.

    Parameters
    ----------
    function : callable
        ``function(design) -> mapping`` of named numbers (a bool is kept as 0 or 1, an int
        as an int) or strings; run inside :func:`~mountctl._fields.hints_silenced`, so that
        the parameter sets it builds from a design do not warn their unit hints per design
        (the design sets hint their ranges once); picklable for a process or
        cluster executor (a module-level function or a :func:`functools.partial` of one).
    designs : sequence
        The designs (e.g. ``HydraulicMount`` instances from :func:`grid`,
        :func:`latin_hypercube` or :func:`monte_carlo`, or dicts).
    executor : concurrent.futures.Executor, optional
        Where the chunks run: serial in this process by default; a ``ProcessPoolExecutor``;
        a dask ``client.get_executor()``.
    path : str or Path, optional
        JSON-lines journal: finished chunks are appended, and rows already in it (same index
        and design hash) are not run again. Its first line records
        :func:`study_fingerprint` of ``function`` and ``study``; a journal with another
        fingerprint, or none, raises a ValueError (use a new path or delete it).
    chunk_size : int, optional
        Designs per task (a whole number >= 1; anything else raises a ValueError naming
        it); by default the smallest that keeps the measured per-task overhead
        below :data:`OVERHEAD_SHARE` of the work, and at least :data:`MIN_TASK_SECONDS` of
        work per task while that leaves eight chunks or more.
    progress : callable, False or None
        ``None``: a live bar on stderr when it is a terminal; ``False``: nothing; a callable
        ``progress(done, total, elapsed_s)`` called after each chunk.
    study : str, optional
        More text that identifies the study in the journal's fingerprint (e.g. a spec
        file's content); needed to tell apart lambdas or closures of the same name.

    Returns
    -------
    pandas.DataFrame
        One row per design: columns ``index``, ``key``, the varying inputs, the outputs
        (NaN where the design failed) and ``error`` ("" when none); ``.attrs`` holds
        ``chunk_size``, ``task_overhead`` (s), ``design_time`` (s) and ``overhead_share``.

    Raises
    ------
    ValueError
        ``path`` is the journal of another study.
    RuntimeError
        A worker process died (e.g. a native crash in ``function``); the designs finished
        until then are in the journal, and the same call resumes from there.
    KeyboardInterrupt
        Ctrl-C: raised again at once, the chunks not started cancelled and every finished
        design in the journal (serially, the designs of the interrupted chunk too).

    Examples
    --------
    >>> from mountctl.sweeps import grid, sweep
    >>> designs = grid(None, {"x": (0.0, 1.0)}, 3)
    >>> table = sweep(lambda d: {"y": 2 * d["x"]}, designs, progress=False)
    >>> table["y"].tolist(), table["error"].tolist()
    ([0.0, 1.0, 2.0], ['', '', ''])
    """
    if not callable(function):
        raise TypeError(f"function must be callable (design -> dict of outputs), got {function!r}")
    designs = list(designs)
    chunk_size = _count(chunk_size, "chunk_size")
    keys = [design_key(d) for d in designs]
    done = _journal(path, study_fingerprint(function, study), function)
    todo = [(i, k, d) for i, (k, d) in enumerate(zip(keys, designs, strict=True))]
    todo = [t for t in todo if (t[0], t[1]) not in done]
    serial = executor is None or isinstance(executor, _Serial)
    overhead = design_time = 0.0
    rows = dict(((i, k), r) for (i, k), r in done.items())
    bar = _Progress(len(todo), progress)

    def record(got):
        _append(path, got)
        for r in got:
            rows[(r["index"], r["key"])] = r
        bar.update(len(got))

    if todo and chunk_size is None:
        t = time.perf_counter()
        _run_serial(function, todo[:1], record)
        design_time = time.perf_counter() - t
        todo = todo[1:]
        overhead = 0.0 if serial else _task_overhead(executor)
        work = max(design_time, 1e-9)
        need = math.ceil(overhead / (OVERHEAD_SHARE * work))
        floor = min(math.ceil(MIN_TASK_SECONDS / work), math.ceil(len(todo) / 8))
        chunk_size = max(1, min(max(need, floor), len(todo)))
    chunk_size = chunk_size or 1
    chunks = [todo[j : j + chunk_size] for j in range(0, len(todo), chunk_size)]
    if serial:
        for c in chunks:  # each chunk journaled as it finishes; Ctrl-C keeps the finished rows
            _run_serial(function, c, record)
    else:
        _run_parallel(function, chunks, executor, record, lambda: _died(path, rows, keys))
    ordered = [rows[(i, k)] for i, k in enumerate(keys)]
    return sweep_frame(
        ordered,
        design_inputs(designs),
        chunk_size=chunk_size,
        task_overhead=overhead,
        design_time=design_time,
    )


def _count(value, name: str):
    """A count option: None, or an int >= 1 (a bool, a float or 0 is an error naming it)."""
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise ValueError(f"{name} must be a whole number >= 1, got {value!r}")
    if value < 1:
        raise ValueError(f"{name} must be >= 1, got {value!r}")
    return int(value)


def _run_serial(function, chunk, record) -> list:
    """Run one chunk in this process and journal it; on Ctrl-C journal the finished designs."""
    got: list = []
    try:
        _run_chunk(function, chunk, got)
    except BaseException:
        record(got)
        raise
    record(got)
    return got


def _run_parallel(function, chunks, executor, record, died) -> None:
    """Submit the chunks, journal each as it finishes; on Ctrl-C cancel the rest at once."""
    futures: list = []
    pending: set = set()
    try:
        for c in chunks:
            futures.append(executor.submit(_run_chunk, function, c))
            pending.add(futures[-1])
        for fut in cf.as_completed(futures):
            pending.discard(fut)
            record(fut.result())
    except KeyboardInterrupt:
        for fut in futures:
            fut.cancel()
        for fut in futures:  # chunks that finished while the interrupt arrived
            if fut.done() and not fut.cancelled() and fut.exception() is None:
                if fut in pending:
                    pending.discard(fut)
                    record(fut.result())
        raise
    except Exception as exc:
        # a dead process pool, or dask's KilledWorker (a task that kept killing its workers)
        if not (isinstance(exc, cf.BrokenExecutor) or type(exc).__name__ == "KilledWorker"):
            raise
        for fut in futures:  # chunks that finished before the worker died
            if fut in pending and fut.done() and not fut.cancelled() and fut.exception() is None:
                record(fut.result())
        raise RuntimeError(died()) from exc


def abandon(executor) -> None:
    """Stop an executor at once after an interrupt: its queue cancelled, nothing waited for.

    A ``ProcessPoolExecutor``'s worker processes are terminated (the chunks they ran are
    lost, the finished ones are in the journal); a dask ``ClientExecutor`` is shut down
    without waiting; ``None`` (the serial default) needs nothing.

    Parameters
    ----------
    executor : concurrent.futures.Executor or None
        The executor a sweep ran on.
    """
    if executor is None:
        return
    manager = getattr(executor, "_executor_manager_thread", None)
    if manager is not None:
        _forgive_cancelled_futures(manager)
    for proc in dict(getattr(executor, "_processes", None) or {}).values():
        if proc.is_alive():  # first: the pool then breaks and cleans up without waiting
            proc.terminate()
    try:
        executor.shutdown(wait=False, cancel_futures=True)
    except TypeError:  # dask's ClientExecutor: no cancel_futures (sweep cancelled them)
        executor.shutdown(wait=False)


def _forgive_cancelled_futures(manager: threading.Thread) -> None:
    """Keep a process pool's manager thread from printing a traceback after an interrupt.

    When the workers are terminated, the pool's manager thread marks every pending future
    broken; on CPython 3.11 it also does so for the futures the sweep has just cancelled, and
    ``Future.set_exception`` then raises ``InvalidStateError`` in that thread (a traceback on
    standard error, nothing lost). This hook drops that one exception of that one thread and
    passes every other to the hook before it.
    """
    previous = threading.excepthook

    def hook(args) -> None:
        if args.thread is manager and issubclass(args.exc_type, cf.InvalidStateError):
            return
        previous(args)

    threading.excepthook = hook


def exit_with_parent(parent: int, interval: float = 0.5) -> None:
    """Make this worker process end when the process ``parent`` is gone (an initializer).

    A ``ProcessPoolExecutor``'s workers outlive a parent killed with SIGKILL (they hold the
    ends of their own task queue); given as ``initializer=exit_with_parent,
    initargs=(os.getpid(),)``, each worker checks every ``interval`` seconds and exits once
    its parent has changed.

    Parameters
    ----------
    parent : int
        The process id of the sweep's process.
    interval : float
        Seconds between checks.
    """

    def watch():
        while os.getppid() == parent:
            time.sleep(interval)
        os._exit(1)

    threading.Thread(target=watch, name="exit-with-parent", daemon=True).start()


def _died(path, rows, keys) -> str:
    finished = sum((i, k) in rows for i, k in enumerate(keys))
    where = (
        f"kept in the journal {path}; the same sweep with this path resumes from there"
        if path is not None
        else "not kept (no path given); give path= to make a sweep resumable"
    )
    return (
        f"a worker process died (a crash in the swept function?); {finished} of {len(keys)} "
        f"designs are finished and {where}"
    )


def _append(path, rows) -> None:
    """Append the rows to the journal in one write, flushed to disk."""
    if path is None or not rows:
        return
    _write_lines(path, [_line(r) for r in rows])


def _write_lines(path, lines) -> None:
    """Append whole lines to ``path`` in one write, then ``flush`` and ``fsync``."""
    data = "".join(lines).encode("utf-8")
    fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT | os.O_NOFOLLOW, 0o644)
    try:
        view = memoryview(data)
        while view:
            view = view[os.write(fd, view) :]
        os.fsync(fd)
    finally:
        os.close(fd)
