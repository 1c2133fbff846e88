"""Writing a file so that readers see the old content or the new, never a part of it, and the
one CSV writer of every table the package writes (results, sweeps, measured tables)."""

from __future__ import annotations

import contextlib
import os
import re
import stat
import sys
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd

__all__ = ["os_error", "process_alive", "write_atomic", "write_csv"]


def os_error(err, message: str) -> OSError:
    """An ``OSError`` whose text is ``message`` alone (no ``[Errno n]``), with ``errno`` set.

    Parameters
    ----------
    err : int or None
        The error number.
    message : str
        The text, naming the file.

    Returns
    -------
    OSError
    """
    exc = OSError(message)
    exc.errno = err
    return exc


def write_atomic(path, write) -> Path:
    """Write ``path`` through a temporary file in its folder, then ``os.replace`` it into place.

    The temporary file is created with ``O_EXCL`` under a unique name (``tempfile.mkstemp``
    in the same folder, so nobody else's file is ever written through), flushed to disk
    before the replace and given the mode a new file would get (or the old file's mode).
    Temporary files that a killed process left beside ``path`` are removed.

    Parameters
    ----------
    path : str or Path
        The file.
    write : callable
        ``write(tmp)`` writes the whole content to the temporary path ``tmp`` (an empty
        file that exists).

    Returns
    -------
    Path

    Raises
    ------
    OSError
        ``cannot write <path>: <reason>``; the temporary file is removed and ``path`` keeps its
        old content.
    """
    path = Path(path)
    tmp = None
    try:
        _remove_leftovers(path)
        fd, name = tempfile.mkstemp(
            prefix=f".{path.name}.{os.getpid()}.", suffix=".tmp", dir=path.parent
        )
        os.close(fd)
        tmp = Path(name)
        write(tmp)
        fd = os.open(tmp, os.O_RDONLY | os.O_NOFOLLOW)
        try:
            os.fsync(fd)
            os.fchmod(fd, _mode(path))
        finally:
            os.close(fd)
        os.replace(tmp, path)
        tmp = None
    except OSError as exc:
        raise os_error(exc.errno, f"cannot write {path}: {exc.strerror or exc}") from None
    finally:
        if tmp is not None:
            tmp.unlink(missing_ok=True)
    return path


def _mode(path: Path) -> int:
    """The mode of the file that ``path`` replaces, or of a new file (0666 less the umask)."""
    try:
        return stat.S_IMODE(os.stat(path).st_mode)
    except OSError:
        return 0o666 & ~_umask()


def _umask() -> int:
    """The process's umask, read without changing it (Linux); 022 where it cannot be read."""
    try:
        with open("/proc/self/status", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    return 0o022


_LEFTOVER = re.compile(r"^\.(.+)\.(\d+)\.[^.]+\.tmp$")


def _remove_leftovers(path: Path) -> None:
    """Remove the temporary files of ``path`` whose writing process is gone."""
    try:
        names = os.listdir(path.parent)
    except OSError:
        return
    for entry in names:
        m = _LEFTOVER.match(entry)
        if m and m[1] == path.name and not process_alive(int(m[2])):
            with contextlib.suppress(OSError):
                os.remove(path.parent / entry)


def process_alive(pid: int) -> bool:
    """Whether a process exists (one of another user's counts as alive).

    Parameters
    ----------
    pid : int
        The process id.

    Returns
    -------
    bool
    """
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError):
        return True
    return True


def write_csv(path, table, *, float_format=None) -> Path | None:
    """Write a table as a tidy CSV (a header, one row per point), atomically.

    Parameters
    ----------
    path : str, Path or None
        The file, written to a temporary file in its folder and then ``os.replace``-d into
        place (:func:`write_atomic`); None writes to standard output.
    table : pandas.DataFrame or dict of str to array_like
        The columns, names with their units (``freq_hz``); a dict's arrays are flattened and
        must be of one length. Flags (booleans) are written 0/1, NaN as ``nan``.
    float_format : str, optional
        A ``%`` format of the floats (``"%.6g"``); by default every digit (the shortest text
        that reads back to the same double).

    Returns
    -------
    Path or None
        The file written (None for standard output).

    Raises
    ------
    ValueError
        Columns of different lengths.
    OSError
        ``cannot write <path>: <reason>``; ``path`` keeps its old content.

    Examples
    --------
    >>> write_csv(None, {"freq_hz": [5.0, 10.0], "cavitation": [False, True]})
    freq_hz,cavitation
    5.0,0
    10.0,1
    """
    frame = table if isinstance(table, pd.DataFrame) else _frame(table)
    flags = {c: int for c in frame.columns if pd.api.types.is_bool_dtype(frame[c])}
    frame = frame.astype(flags) if flags else frame
    options = dict(index=False, lineterminator="\n", na_rep="nan", float_format=float_format)
    if path is None:
        frame.to_csv(sys.stdout, **options)
        return None
    return write_atomic(path, lambda tmp: frame.to_csv(tmp, encoding="utf-8", **options))


def _frame(columns: dict) -> pd.DataFrame:
    """A DataFrame of equal-length columns (each flattened); a ValueError names the lengths."""
    data = {str(k): np.asarray(v).ravel() for k, v in columns.items()}
    if len({d.size for d in data.values()}) > 1:
        raise ValueError(f"columns of different lengths: { {k: d.size for k, d in data.items()} }")
    return pd.DataFrame(data)
