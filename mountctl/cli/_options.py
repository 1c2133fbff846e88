"""Shared pieces of the computing subcommands (``stiffness``, ``engine``): the
``START:STOP:COUNT`` grids, the display units, atomic file writes (the package's one CSV
writer) and the cavitation note."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from .._atomic import write_atomic, write_csv

__all__ = [
    "UNITS",
    "cavitation_model",
    "count",
    "linspace",
    "report_cavitation",
    "write_atomic",
    "write_csv",
    "write_figure",
]

# --unit -> (metres per unit, column suffix of a length, column suffix of a stiffness)
UNITS = {"mm": (1e-3, "mm", "n_per_mm"), "m": (1.0, "m", "n_per_m")}


MAX_GRID_POINTS = 10_000_000
"""Most points of a ``START:STOP:COUNT`` grid (80 MB of doubles)."""


def count(option: str):
    """An argparse type of a whole number >= 1 for ``option``; other text is an error naming it.

    Parameters
    ----------
    option : str
        The option, as the messages name it (``"--workers"``).

    Returns
    -------
    callable
        ``parse(text) -> int``.

    Examples
    --------
    >>> count("--n")("12")
    12
    """

    def parse(text: str) -> int:
        try:
            value = int(text, 10)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"{option} must be a whole number >= 1, got {text!r}"
            ) from None
        if value < 1:
            raise argparse.ArgumentTypeError(f"{option} must be >= 1, got {text!r}")
        return value

    parse.__name__ = option.lstrip("-").replace("-", "_")
    return parse


def linspace(text: str) -> np.ndarray:
    """Parse ``START:STOP:COUNT`` as ``numpy.linspace(START, STOP, COUNT)`` (an argparse type).

    Parameters
    ----------
    text : str
        ``"1:50:200"``; a single number is a one-point grid.

    Returns
    -------
    ndarray
    """
    parts = text.split(":")
    try:
        if len(parts) == 1:
            return np.array([float(parts[0])])
        if len(parts) != 3:
            raise ValueError
        start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"{text!r} is not START:STOP:COUNT (e.g. 1:50:200) or a number"
        ) from None
    if count < 1 or not (np.isfinite(start) and np.isfinite(stop)):
        raise argparse.ArgumentTypeError(f"{text!r}: COUNT must be >= 1, START and STOP finite")
    if count > MAX_GRID_POINTS:
        raise argparse.ArgumentTypeError(
            f"{text!r}: COUNT = {count} points is over the limit of {MAX_GRID_POINTS}"
        )
    return np.linspace(start, stop, count)


def write_figure(fig, path) -> None:
    """Save a figure atomically, in the format of its file name's suffix, and close it.

    Parameters
    ----------
    fig : matplotlib Figure
    path : str or Path
    """
    import matplotlib.pyplot as plt

    fmt = Path(path).suffix.lstrip(".") or "png"
    try:
        write_atomic(path, lambda tmp: fig.savefig(tmp, format=fmt, dpi=150))
    finally:
        plt.close(fig)


def cavitation_model(mount) -> str:
    """The mount's ``cavitation`` field (``"flag"`` for a rubber mount, which has no chamber).

    Parameters
    ----------
    mount : RubberMount or HydraulicMount
        The mount of a result.

    Returns
    -------
    str
    """
    return getattr(mount, "cavitation", "flag")


def report_cavitation(mask, labels, model: str = "flag") -> None:
    """Print one note to standard error when some points cavitate.

    Parameters
    ----------
    mask : array_like of bool
        True where the chamber cavitates (under ``"model"``: where the vapour floor acts).
    labels : array_like of str
        The points, same shape.
    model : {"flag", "model"}
        The mount's ``cavitation`` field.
    """
    mask = np.asarray(mask, bool)
    if not mask.any():
        return
    names = np.asarray(labels)[mask].tolist()
    shown = ", ".join(names[:4]) + (", ..." if len(names) > 4 else "")
    if model == "model":
        what = "the chamber pressure reaches the vapour floor"
        then = "the floor (cavitation='model') holds it there"
    else:
        what = "the chamber pressure falls below the vapour pressure"
        then = "the model (cavitation='flag') does not represent cavitation there"
    print(
        f"mountctl: note: {what} at {len(names)} of {mask.size} points ({shown}); {then} "
        "(marked in the CSV and the plot)",
        file=sys.stderr,
    )
