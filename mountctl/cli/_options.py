"""Shared pieces of the subcommands: the parser, the typed options (counts, numbers,
``START:STOP:COUNT`` grids) that refuse a bad value with one line naming the option and the
value, the display units, the output options and atomic file writes (the package's one CSV
writer), and the cavitation note."""

from __future__ import annotations

import argparse
import math
import re
import sys
from pathlib import Path

import numpy as np

import mountctl

from .._atomic import write_atomic, write_csv
from .._results import auto_harmonics
from .._validate import MAX_HARMONICS
from ..warnings import VALIDITY_WARNINGS

__all__ = [
    "MOUNTS",
    "UNITS",
    "Parser",
    "add_harmonics_option",
    "add_output_options",
    "add_study_options",
    "count",
    "grid",
    "harmonics_label",
    "harmonics_option",
    "load_params",
    "log_lines",
    "output_folder",
    "positive",
    "report_cavitation",
    "report_limits",
    "report_points",
    "write_atomic",
    "write_csv",
    "write_figure",
    "write_outputs",
    "write_text",
]

# --unit -> (metres per unit, column suffix of a length, column suffix of a stiffness)
UNITS = {"mm": (1e-3, "mm", "n_per_mm"), "m": (1.0, "m", "n_per_m")}


MAX_GRID_POINTS = 10_000_000
"""Most points of a ``START:STOP:COUNT`` grid (80 MB of doubles)."""


class Parser(argparse.ArgumentParser):
    """The command line's parser: a word that starts with a minus sign and a digit
    (``-1:50:10``, ``-1e-3``, ``-.5``) is a value, never an option (no option of mountctl
    looks like one), so that a negative value reaches its option's check and is named there.
    """

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = re.compile(r"^-\.?\d")


def count(maximum: int | None = None):
    """An argparse type of a whole number from 1 (to ``maximum``).

    Anything else (``1.5``, ``0``, ``-2``, ``two``) is refused with the value; nothing is
    rounded. Argparse names the option: ``argument --n: must be a whole number >= 1, got
    '1.5'``.

    Parameters
    ----------
    maximum : int, optional
        The largest count accepted.

    Returns
    -------
    callable
        ``parse(text) -> int``.

    Examples
    --------
    >>> count()("12")
    12
    >>> count()("1.5")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: must be a whole number >= 1, got '1.5'
    """
    valid = "a whole number >= 1" if maximum is None else f"a whole number from 1 to {maximum}"

    def parse(text: str) -> int:
        try:
            value = int(text, 10)
        except ValueError:
            value = 0
        if value < 1 or (maximum is not None and value > maximum):
            raise argparse.ArgumentTypeError(f"must be {valid}, got {text!r}")
        return value

    return parse


def harmonics_option(maximum: int):
    """An argparse type of a harmonic count: a whole number from 1 to ``maximum``, or ``auto``
    (each point raises its own H until its first harmonic settles).

    Parameters
    ----------
    maximum : int
        The largest H accepted.

    Returns
    -------
    callable
        ``parse(text) -> int or "auto"``.

    Examples
    --------
    >>> harmonics_option(64)("auto"), harmonics_option(64)("7")
    ('auto', 7)
    """
    whole = count(maximum)

    def parse(text: str):
        if text.strip().lower() == "auto":
            return "auto"
        try:
            return whole(text)
        except argparse.ArgumentTypeError:
            raise argparse.ArgumentTypeError(
                f"must be a whole number from 1 to {maximum} or auto, got {text!r}"
            ) from None

    return parse


def add_harmonics_option(parser, default: int, each: str, note: str = "") -> None:
    """``--harmonics H``: the harmonics balanced, 1 to ``MAX_HARMONICS`` or ``auto``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The subcommand's parser.
    default : int
        H without the option.
    each : str
        What takes its own H under ``auto`` (``"point"``, ``"speed"``, ``"table row"``).
    note : str
        Said of the default in the help, after ``default H``.
    """
    parser.add_argument(
        "--harmonics",
        type=harmonics_option(MAX_HARMONICS),
        default=default,
        metavar="H",
        help=f"harmonics balanced, 1 to {MAX_HARMONICS} or auto (each {each} at the H that "
        f"settles its first harmonic to 1e-4; default {default}{note})",
    )


def harmonics_label(result) -> str:
    """``"H = 7"``, or ``"H = 3-9 (auto)"`` for a result whose points took their own H.

    Parameters
    ----------
    result
        A result with ``harmonics`` and, under ``harmonics="auto"``, ``point_harmonics``.

    Returns
    -------
    str
    """
    span = auto_harmonics(result)
    if span is None:
        return f"H = {result.harmonics}"
    lo, hi = span
    return f"H = {lo} (auto)" if lo == hi else f"H = {lo}-{hi} (auto)"


def _finite(text: str, what: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be {what}, got {text!r}")
    return value


def positive(what: str = "a finite number > 0", zero: str = ""):
    """An argparse type of a finite number > 0; other text is refused with the value.

    Parameters
    ----------
    what : str
        The valid values in words, for the message.
    zero : str
        What to do instead of giving 0, appended to the message of a zero.

    Returns
    -------
    callable
        ``parse(text) -> float``.

    Examples
    --------
    >>> positive(zero="omit the option")("0")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: must be a finite number > 0, got '0': omit the option
    """

    def parse(text: str) -> float:
        value = _finite(text, what)
        if value <= 0:
            more = f": {zero}" if zero and value == 0 else ""
            raise argparse.ArgumentTypeError(f"must be {what}, got {text!r}{more}")
        return value

    return parse


def grid(unit: str, what: str, *, positive: bool = False, maximum: float | None = None):
    """An argparse type of ``START:STOP:COUNT`` as ``numpy.linspace(START, STOP, COUNT)``.

    A single number is a one-point grid. The grid lies between its ends, so the ends are
    checked: finite, >= 0 (> 0 with ``positive``), at most ``maximum``; COUNT is a whole
    number from 1 to :data:`MAX_GRID_POINTS`. Each error names the end at fault and the text;
    argparse names the option (``argument --freq: START = -1 Hz is negative: ...``).

    Parameters
    ----------
    unit : str
        The values' unit (``"Hz"``).
    what : str
        What the values are, plural (``"frequencies"``).
    positive : bool
        Zero is refused too.
    maximum : float, optional
        The largest value accepted, in ``unit``.

    Returns
    -------
    callable
        ``parse(text) -> ndarray``.

    Examples
    --------
    >>> grid("Hz", "frequencies")("1:50:3")
    array([ 1. , 25.5, 50. ])
    >>> grid("Hz", "frequencies")("-1:50:10")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: START = -1 Hz is negative: frequencies are >= 0 Hz (got '-1:50:10')
    """
    low = "> 0" if positive else ">= 0"
    count_of = count(MAX_GRID_POINTS)

    def number(part: str) -> float:
        return _finite(part, f"a finite number of {unit}")

    def parse(text: str) -> np.ndarray:
        parts = text.split(":")
        if len(parts) not in (1, 3):
            raise argparse.ArgumentTypeError(
                f"{text!r} is not START:STOP:COUNT (e.g. 1:50:200) or a number"
            )
        names = ("START", "STOP", "COUNT") if len(parts) == 3 else ("",)

        def read(name, part, convert):
            try:
                return convert(part)
            except argparse.ArgumentTypeError as exc:
                where = f"{name} " if name else ""
                raise argparse.ArgumentTypeError(f"{where}{exc} (in {text!r})") from None

        ends = [read(name, part, number) for name, part in zip(names, parts[:2], strict=False)]
        n = read("COUNT", parts[2], count_of) if len(parts) == 3 else 1
        for name, value in zip(names, ends, strict=False):
            at = f"{name} = {value:g} {unit}" if name else f"{value:g} {unit}"
            if value <= 0 if positive else value < 0:
                sign = "zero" if value == 0 else "negative"
                raise argparse.ArgumentTypeError(
                    f"{at} is {sign}: {what} are {low} {unit} (got {text!r})"
                )
            if maximum is not None and value > maximum:
                raise argparse.ArgumentTypeError(
                    f"{at} is over the limit of {maximum:g} {unit} (got {text!r})"
                )
        return np.linspace(ends[0], ends[-1], n)

    return parse


def add_study_options(parser) -> None:
    """The arguments of a command that reads a design study: ``SPEC.toml``, ``--out DIR``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The subcommand's parser.
    """
    parser.add_argument("spec", metavar="SPEC.toml", help="the design study")
    parser.add_argument("--out", required=True, metavar="DIR", help="output folder")


def log_lines(quiet: bool):
    """The command's log: one line per call on standard error, none under ``--quiet``.

    Parameters
    ----------
    quiet : bool
        The ``--quiet`` flag.

    Returns
    -------
    callable
        ``log(line)``.
    """
    return (lambda line: None) if quiet else (lambda line: print(line, file=sys.stderr))


def write_text(path, text: str) -> None:
    """Write a UTF-8 text file (a report) atomically.

    Parameters
    ----------
    path : str or Path
    text : str
    """
    write_atomic(path, lambda tmp: Path(tmp).write_text(text, encoding="utf-8"))


def output_folder(path) -> Path:
    """The ``--out`` folder, created with its parents when missing.

    Parameters
    ----------
    path : str or Path
        The folder.

    Returns
    -------
    Path

    Raises
    ------
    ValueError
        ``path`` (or a parent) exists and is not a folder: one line naming it.
    """
    out = Path(path)
    for p in (out, *out.parents):
        if p.exists() and not p.is_dir():
            raise ValueError(
                f"--out {path}: {p} is a file, not a folder; give a folder to write the "
                "results into (it is created if missing)"
            )
    out.mkdir(parents=True, exist_ok=True)
    return out


def add_output_options(parser) -> None:
    """``--unit``, ``--csv``, ``--plot`` and ``--quiet`` of a command that writes a table and
    a figure (read back by :func:`write_outputs`).

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The subcommand's parser.
    """
    parser.add_argument(
        "--unit", choices=sorted(UNITS), default="mm", help="unit of lengths (default: mm)"
    )
    parser.add_argument(
        "--csv", metavar="PATH", help="write the tidy CSV here ('-': standard output)"
    )
    parser.add_argument("--plot", metavar="PATH", help="write the figure here (PNG, PDF, SVG)")
    parser.add_argument(
        "--quiet", action="store_true", help="no notes or log lines (errors still print)"
    )


MOUNTS = mountctl.HydraulicMount | mountctl.RubberMount
"""The parameter sets a ``MOUNT.toml`` may hold."""


def load_params(path, kind, what: str):
    """The parameter set of a TOML file, refused unless it is of ``kind``.

    Parameters
    ----------
    path : str
        The TOML file.
    kind : type or union of types
        The parameter sets accepted (e.g. :data:`MOUNTS`).
    what : str
        Their name in the message (``"a mount"``).

    Returns
    -------
    The parameter set.

    Raises
    ------
    ValueError
        For another parameter set (named), or a file :func:`mountctl.load_toml` refuses.
    """
    params = mountctl.load_toml(path)
    if not isinstance(params, kind):
        raise ValueError(f"{path}: holds {type(params).__name__} parameters, not {what}")
    return params


def write_outputs(args, table: dict, figure) -> int:
    """Write the tidy CSV (``--csv``; standard output without ``--csv`` and ``--plot``) and
    the figure (``--plot``), then one ``wrote`` line per file unless ``--quiet``.

    Parameters
    ----------
    args : argparse.Namespace
        ``csv``, ``plot``, ``quiet`` (from :func:`add_output_options`).
    table : dict
        Column name -> values.
    figure : callable
        ``figure() -> matplotlib Figure``, called only for ``--plot``.

    Returns
    -------
    int
        0; a file that cannot be written raises (:func:`mountctl.cli.main` tells it in one
        line).
    """
    if args.csv or not args.plot:
        write_csv(None if args.csv == "-" else args.csv, table, float_format="%.6g")
    if args.plot:
        write_figure(figure(), args.plot)
    for path in filter(lambda x: x not in (None, "-"), (args.csv, args.plot)):
        if not args.quiet:
            print(f"mountctl: wrote {path}", file=sys.stderr)
    return 0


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


def report_points(result, runs_of) -> None:
    """Print the notes on a result's points to standard error: where the chamber cavitates
    (:func:`report_cavitation`), then each model limit passed (:func:`report_limits`).

    Parameters
    ----------
    result : EngineResponseResult or DynamicStiffnessResult
        With ``cavitation``, ``validity`` and ``mount``.
    runs_of : callable
        ``runs_of(mask) -> list of str``: the runs of neighbouring points of a mask of the
        result's shape, as text (``"X = 1 mm at 9.5-32.5 Hz"``, ``"372-488 rpm"``).
    """
    model = getattr(result.mount, "cavitation", "flag")  # a rubber mount has no chamber
    report_cavitation(result.cavitation, runs_of, model)
    report_limits(result.validity, runs_of)


def _named(mask, runs_of) -> tuple[int, str]:
    """How many points ``mask`` holds and the first four runs of them (``runs_of(mask)``,
    ``"X = 1 mm at 9.5-32.5 Hz"``) as one text."""
    names = list(runs_of(mask))
    return int(np.count_nonzero(mask)), ", ".join(names[:4]) + (", ..." if len(names) > 4 else "")


def report_cavitation(mask, runs_of, model: str = "flag") -> None:
    """Print one note to standard error when some points cavitate.

    Parameters
    ----------
    mask : array_like of bool
        True where the chamber cavitates (under ``"model"``: where the vapour floor acts).
    runs_of : callable
        Names the runs of a mask (see :func:`report_points`).
    model : {"flag", "model"}
        The mount's ``cavitation`` field.
    """
    mask = np.asarray(mask, bool)
    if not mask.any():
        return
    count, shown = _named(mask, runs_of)
    if model == "model":
        what = "the chamber pressure reaches the vapour floor"
        then = "the floor (cavitation='model') holds it there"
    else:
        what = "the chamber pressure falls below the vapour pressure"
        then = "the model (cavitation='flag') does not represent cavitation there"
    print(
        f"mountctl: note: {what} at {count} of {mask.size} points ({shown}); {then} "
        "(marked in the CSV and the plot)",
        file=sys.stderr,
    )


def report_limits(validity, runs_of) -> None:
    """Print one note to standard error per model limit (other than cavitation, which
    :func:`report_cavitation` reports) that some points pass.

    Parameters
    ----------
    validity : dict of str to array_like of bool
        A result's ``.validity`` masks.
    runs_of : callable
        Names the runs of a mask (see :func:`report_points`).
    """
    for kind, mask in validity.items():
        mask = np.asarray(mask, bool)
        if kind == "cavitation" or not mask.any():
            continue
        count, shown = _named(mask, runs_of)
        what = VALIDITY_WARNINGS[kind][1]
        print(
            f"mountctl: note: {what} at {count} of {mask.size} points ({shown}) "
            "(the CSV's model_limits column names them)",
            file=sys.stderr,
        )
