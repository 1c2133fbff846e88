"""Measured dynamic-stiffness tables as CSV, units named in the header, SI inside.

An elastomer test machine exports one row per operating point: the frequency, the
zero-to-peak displacement amplitude, the magnitude of the first-harmonic dynamic stiffness
|K*| = |F1 / X1| and its loss angle. The header names each column with its unit::

    freq_hz,amplitude_mm,stiffness_n_per_mm,loss_angle_deg
    5.0,0.1,402.3,8.1

An amplitude of 0 stands for the small-amplitude (linear) limit.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..mount.results import write_csv

__all__ = ["StiffnessTable", "read_stiffness_csv", "write_stiffness_csv"]

# column name -> (quantity, factor to SI)
_COLUMNS = {
    "freq_hz": ("freq", 1.0),
    "amplitude_m": ("amplitude", 1.0),
    "amplitude_mm": ("amplitude", 1e-3),
    "stiffness_n_per_m": ("magnitude", 1.0),
    "stiffness_n_per_mm": ("magnitude", 1e3),
    "loss_angle_deg": ("loss_angle", 1.0),
    "pressure_pa": ("pressure", 1.0),
    "pressure_kpa": ("pressure", 1e3),
}
# columns a computed result's ``to_csv`` adds (model outputs, not measurements): accepted, not read
_DERIVED = ("min_pressure_kpa", "min_pressure_pa", "min_linear_pressure_kpa", "cavitation")
_REQUIRED = ("freq", "amplitude", "magnitude", "loss_angle")
_QUANTITIES = {"freq", "amplitude", "magnitude", "loss_angle", "pressure"}


@dataclass(frozen=True, eq=False)
class StiffnessTable:
    """A measured dynamic-stiffness table, one entry per operating point, SI units.

    Parameters
    ----------
    freq : ndarray
        Frequencies, Hz.
    amplitude : ndarray
        Zero-to-peak displacement amplitudes X, m (0: the small-amplitude limit).
    magnitude : ndarray
        |K*| = |F1 / X1|, N/m.
    loss_angle : ndarray
        Loss angle arg K*, degrees.
    pressure : ndarray or None
        First-harmonic amplitude of the chamber gauge pressure, Pa (optional).
    source : str
        Where the table came from (a file name), for reports.
    """

    freq: np.ndarray
    amplitude: np.ndarray
    magnitude: np.ndarray
    loss_angle: np.ndarray
    pressure: np.ndarray | None = None
    source: str = ""

    def __post_init__(self):
        n = None
        for name in ("freq", "amplitude", "magnitude", "loss_angle", "pressure"):
            v = getattr(self, name)
            if v is None:
                continue
            v = np.asarray(v, float).ravel()
            if n is None:
                n = v.size
            if v.size != n:
                raise ValueError(f"{name} has {v.size} entries, freq has {n}")
            if not np.all(np.isfinite(v)):
                raise ValueError(f"{name} must be finite")
            object.__setattr__(self, name, v)
        if n == 0:
            raise ValueError("the table is empty")

    def __len__(self) -> int:
        return self.freq.size

    @property
    def amplitudes(self) -> np.ndarray:
        """The distinct amplitudes, m, sorted."""
        return np.unique(self.amplitude)


def _number(text: str, row: int, column: str, where: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise ValueError(
            f"{where}: row {row}, column {column!r}: not a number: {text!r}"
        ) from None
    if not math.isfinite(v):
        raise ValueError(f"{where}: row {row}, column {column!r}: not finite: {text!r}")
    if v < 0 and not column.startswith("loss_angle"):
        raise ValueError(f"{where}: row {row}, column {column!r}: negative value {v!r}")
    return v


def _header(names: list[str], where: str) -> dict[str, tuple[str, float]]:
    out = {}
    for raw in names:
        name = raw.strip().lower()
        if name in _DERIVED:
            out[name] = (None, 1.0)
            continue
        if name not in _COLUMNS:
            if name in _QUANTITIES or name in ("stiffness", "frequency"):
                raise ValueError(
                    f"{where}: column {raw!r} has no unit; known columns: {sorted(_COLUMNS)}"
                )
            raise ValueError(f"{where}: unknown column {raw!r}; known: {sorted(_COLUMNS)}")
        quantity = _COLUMNS[name][0]
        if quantity in {q for q, _ in out.values() if q}:
            raise ValueError(f"{where}: column {raw!r} repeats the {quantity} column")
        out[name] = _COLUMNS[name]
    missing = [q for q in _REQUIRED if q not in {q for q, _ in out.values()}]
    if missing:
        raise ValueError(f"{where}: no {missing[0]} column (with its unit, e.g. freq_hz)")
    return out


def read_stiffness_csv(path) -> StiffnessTable:
    """Read a measured dynamic-stiffness table (CSV, units in the header) into SI units.

    Columns: ``freq_hz``; ``amplitude_mm`` or ``amplitude_m`` (zero-to-peak, 0 for the
    small-amplitude limit); ``stiffness_n_per_mm`` or ``stiffness_n_per_m`` (|K*|, first
    harmonic); ``loss_angle_deg``; optionally ``pressure_kpa`` or ``pressure_pa`` (first
    harmonic of the chamber pressure). The model columns a computed result writes
    (``min_pressure_kpa``, ``cavitation``) are accepted and not read, so a result's ``to_csv``
    reads back. Blank lines and lines starting with ``#`` are skipped.

    Parameters
    ----------
    path : str or Path
        The CSV file (UTF-8).

    Returns
    -------
    StiffnessTable
        Hz, m, N/m, degrees, Pa.

    Raises
    ------
    ValueError
        Naming the file, and the row (line number) and column where there is one: an unknown
        column, a column without its unit, a missing or repeated quantity, a value that is not
        a number, not finite or negative, a row of the wrong length, an empty table.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "rig.csv"
    >>> _ = p.write_text("freq_hz,amplitude_mm,stiffness_n_per_mm,loss_angle_deg\\n"
    ...                  "10,1.0,450,30\\n")
    >>> t = read_stiffness_csv(p)
    >>> float(t.amplitude[0]), float(t.magnitude[0])  # m, N/m
    (0.001, 450000.0)
    """
    path = Path(path)
    where = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ValueError(f"{where}: cannot be read: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise ValueError(f"{where}: not UTF-8 text (byte {exc.start})") from None
    lines = [
        (i, line)
        for i, line in enumerate(text.splitlines(), start=1)
        if line.strip() and not line.lstrip().startswith("#")
    ]
    if not lines:
        raise ValueError(f"{where}: empty file, no header")
    rows = list(csv.reader([line for _, line in lines]))
    columns = _header(rows[0], where)
    names = list(columns)
    values: dict[str, list[float]] = {q: [] for q, _ in columns.values() if q}
    for (lineno, _), row in zip(lines[1:], rows[1:], strict=True):
        if len(row) != len(names):
            raise ValueError(f"{where}: row {lineno}: {len(row)} fields, header has {len(names)}")
        for name, cell in zip(names, row, strict=True):
            quantity, factor = columns[name]
            if quantity is None:
                continue
            values[quantity].append(_number(cell.strip(), lineno, name, where) * factor)
    if not values["freq"]:
        raise ValueError(f"{where}: no data rows")
    return StiffnessTable(**values, source=path.name)


def write_stiffness_csv(table: StiffnessTable, path) -> Path:
    """Write a stiffness table as CSV (Hz, mm, N/mm, degrees, kPa) that
    :func:`read_stiffness_csv` reads back.

    Parameters
    ----------
    table : StiffnessTable
        The table (SI units).
    path : str or Path
        The file written.

    Returns
    -------
    Path
    """
    path = Path(path)
    columns = {
        "freq_hz": table.freq,
        "amplitude_mm": table.amplitude * 1e3,
        "stiffness_n_per_mm": table.magnitude * 1e-3,
        "loss_angle_deg": table.loss_angle,
    }
    if table.pressure is not None:
        columns["pressure_kpa"] = table.pressure * 1e-3
    return write_csv(path, columns)  # a temporary file in the folder, then os.replace
