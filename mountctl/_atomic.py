"""Writing a file so that readers see the old content or the new, never a part of it."""

from __future__ import annotations

import os
import threading
from pathlib import Path

__all__ = ["os_error", "write_atomic"]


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

    Parameters
    ----------
    path : str or Path
        The file.
    write : callable
        ``write(tmp)`` writes the whole content to the temporary path ``tmp``.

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
    tmp = path.with_name(f".{path.name}.{os.getpid()}.{threading.get_ident()}.tmp")
    try:
        write(tmp)
        os.replace(tmp, path)
    except OSError as exc:
        raise os_error(exc.errno, f"cannot write {path}: {exc.strerror or exc}") from None
    finally:
        tmp.unlink(missing_ok=True)
    return path
