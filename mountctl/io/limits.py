"""Reading an input file whole, up to a size limit: a file that is too large (or endless, such
as ``/dev/zero``), unreadable or not UTF-8 is a ``ValueError`` naming the file."""

from __future__ import annotations

from pathlib import Path

__all__ = ["MAX_TABLE_BYTES", "read_limited"]

MAX_TABLE_BYTES = 64 << 20
"""Largest measured table read, bytes (64 MB: millions of rows)."""


def read_limited(path, limit: int, what: str = "file", *, encoding: str = "utf-8") -> str:
    """The text of ``path``, read up to ``limit`` bytes; anything else a ValueError.

    Parameters
    ----------
    path : str or Path
        The file.
    limit : int
        The largest size accepted, bytes.
    what : str
        What the file should be, for the message (``"parameter file"``).
    encoding : str
        ``"utf-8"``, or ``"utf-8-sig"`` to drop a byte-order mark.

    Returns
    -------
    str

    Raises
    ------
    ValueError
        ``<path>: cannot be read: <reason>``, ``<path>: larger than <limit> bytes; not a
        <what>`` or ``<path>: not UTF-8 text (byte <n>)``.

    Examples
    --------
    >>> read_limited("/dev/zero", 1000, "spec")
    Traceback (most recent call last):
    ...
    ValueError: /dev/zero: larger than 1000 bytes; not a spec
    """
    path = Path(path)
    try:
        with path.open("rb") as fh:
            raw = fh.read(limit + 1)
    except OSError as exc:
        raise ValueError(f"{path}: cannot be read: {exc.strerror or exc}") from None
    if len(raw) > limit:
        raise ValueError(f"{path}: larger than {limit} bytes; not a {what}")
    try:
        return raw.decode(encoding)
    except UnicodeDecodeError as exc:
        raise ValueError(f"{path}: not UTF-8 text (byte {exc.start})") from None
