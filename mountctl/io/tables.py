"""Measured dynamic-stiffness tables as CSV, units named in the header, SI inside.

An elastomer test machine exports one row per operating point: the frequency, the
zero-to-peak displacement amplitude, the magnitude of the first-harmonic dynamic stiffness
|K*| = |F1 / X1| and its loss angle. The header names each column with its unit::

    freq_hz,amplitude_mm,stiffness_n_per_mm,loss_angle_deg
    5.0,0.1,402.3,8.1

An amplitude of 0 stands for the small-amplitude (linear) limit.
"""

from __future__ import annotations

import io
import math
import re
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from .._atomic import write_csv
from .._fields import specs
from .._validate import MAX_PLAUSIBLE_AMPLITUDE
from ..mount.params import HydraulicMount
from .limits import MAX_TABLE_BYTES, read_limited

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
_DERIVED = (
    "min_pressure_kpa",
    "min_pressure_pa",
    "min_linear_pressure_kpa",
    "cavitation",
    "model_limits",
    "stable",
    "max_multiplier",
    "harmonics",
    "truncation",
)
_REQUIRED = ("freq", "amplitude", "magnitude", "loss_angle")


@dataclass(frozen=True, eq=False)
class StiffnessTable:
    """A measured dynamic-stiffness table, one entry per operating point, SI units.

    Parameters
    ----------
    freq : ndarray
        Frequencies, Hz (> 0).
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
                i = int(np.flatnonzero(~np.isfinite(v))[0])
                raise ValueError(f"{name}[{i}] = {float(v[i])!r} must be finite")
            object.__setattr__(self, name, v)
        if n == 0:
            raise ValueError("the table is empty")
        if np.any(self.amplitude < 0):
            i = int(np.flatnonzero(self.amplitude < 0)[0])
            raise ValueError(f"amplitude[{i}] = {float(self.amplitude[i])!r} m, must be >= 0")
        if np.any(self.amplitude > MAX_PLAUSIBLE_AMPLITUDE):
            i = int(np.flatnonzero(self.amplitude > MAX_PLAUSIBLE_AMPLITUDE)[0])
            where = f" ({self.source})" if self.source else ""
            warnings.warn(
                f"stiffness table{where}: amplitude[{i}] = {float(self.amplitude[i])!r} m is "
                f"over {MAX_PLAUSIBLE_AMPLITUDE * 1e3:g} mm, beyond a mount's travel: it looks "
                "like mm (amplitudes are in m; a CSV column amplitude_mm is converted)",
                UserWarning,
                stacklevel=3,
            )
        if np.any(self.freq <= 0):
            i = int(np.flatnonzero(self.freq <= 0)[0])
            raise ValueError(f"freq[{i}] = {float(self.freq[i])!r} Hz, must be > 0")

    def __len__(self) -> int:
        return self.freq.size

    @property
    def amplitudes(self) -> np.ndarray:
        """The distinct amplitudes, m, sorted."""
        return np.unique(self.amplitude)


def _number(text: str, row: int, column: str, where: str, quantity: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise ValueError(
            f"{where}: row {row}, column {column!r}: not a number: {text!r}"
        ) from None
    if not math.isfinite(v):
        raise ValueError(f"{where}: row {row}, column {column!r}: not finite: {text!r}")
    if quantity == "freq" and v <= 0:
        raise ValueError(
            f"{where}: row {row}, column {column!r}: frequency {v!r} Hz, must be > 0 (a "
            "dynamic-stiffness test point)"
        )
    if v < 0 and quantity != "loss_angle":
        raise ValueError(f"{where}: row {row}, column {column!r}: negative value {v!r}")
    return v


# a unit in brackets, ``freq [Hz]`` or ``freq (Hz)``: the spelling -> the column name's suffix
_UNITS = {
    "hz": "hz",
    "m": "m",
    "mm": "mm",
    "n/m": "n_per_m",
    "n/mm": "n_per_mm",
    "deg": "deg",
    "°": "deg",
    "pa": "pa",
    "kpa": "kpa",
}
_BRACKETED = re.compile(
    r"^(?P<stem>[a-z][a-z_ ]*?)\s*(?:\[(?P<u1>[^\]]*)\]|\((?P<u2>[^)]*)\))$", re.IGNORECASE
)
# the stem of a quantity's column names -> the quantity; other words for a stem
_STEMS = {
    "freq": "freq",
    "amplitude": "amplitude",
    "stiffness": "magnitude",
    "loss_angle": "loss_angle",
    "pressure": "pressure",
}
_ALIASES = {"frequency": "freq", "magnitude": "stiffness"}
_SPELLING = {"hz": "Hz", "n_per_m": "N/m", "n_per_mm": "N/mm", "pa": "Pa", "kpa": "kPa"}


def _column_name(raw: str) -> str:
    """The column name of a header cell: lower case, a unit in brackets as the suffix
    (``Freq [Hz]`` -> ``freq_hz``, ``loss angle (deg)`` -> ``loss_angle_deg``)."""
    name = raw.strip().lower()
    m = _BRACKETED.match(name)
    if m is None:
        return name
    unit = _bracket_unit(m)
    if unit not in _UNITS:
        return name
    return f"{_stem(m['stem'])}_{_UNITS[unit]}"


def _bracket_unit(match) -> str:
    """The unit of a :data:`_BRACKETED` match, from its square or its round brackets."""
    return (match["u1"] if match["u1"] is not None else match["u2"]).strip()


def _stem(text: str) -> str:
    """``loss angle`` -> ``loss_angle``: blanks and underscores as one underscore."""
    return re.sub(r"[\s_]+", "_", text).strip("_")


def _forms(quantity: str) -> str:
    """The accepted names of a quantity's columns, each with its bracket form."""
    out = []
    for name, (q, _) in _COLUMNS.items():
        if q == quantity:
            unit = max((u for u in _UNITS.values() if name.endswith("_" + u)), key=len)
            stem = name.removesuffix("_" + unit)
            out.append(f"{name} ('{stem} [{_SPELLING.get(unit, unit)}]')")
    return " or ".join(out)


def _accepted() -> str:
    required = "; ".join(_forms(q) for q in _REQUIRED)
    return (
        f"accepted columns: {required}; optionally {_forms('pressure')}; and a computed "
        f"result's model columns {', '.join(_DERIVED)} (not read)"
    )


def _unknown(raw: str, index: int) -> str:
    """What is wrong with a header cell that names no column, and what to write instead."""
    text = raw.strip()
    if not text:
        return f"column {index} has no name; {_accepted()}"
    m = _BRACKETED.match(text)
    stem = _stem(m["stem"].lower()) if m else text.lower()
    quantity = _STEMS.get(_ALIASES.get(stem, stem))
    if quantity is None:
        for sep in (";", "\t"):
            if sep in text:
                return f"unknown column {raw!r}: the columns are separated by commas, not {sep!r}"
        return f"unknown column {raw!r}; {_accepted()}"
    if m is None:
        return f"column {raw!r} has no unit: give {_forms(quantity)}"
    if stem in _ALIASES:
        return f"column {raw!r}: the {quantity} column is spelled {_forms(quantity)}"
    unit = _bracket_unit(m)
    return f"column {raw!r}: {unit!r} is not a unit the reader converts: give {_forms(quantity)}"


def _header(names: list[str], where: str) -> list[tuple[str, str | None, float]]:
    """(column as in the file, quantity or None for a column not read, factor to SI) per
    column."""
    out = []
    for i, raw in enumerate(names, start=1):
        name = _column_name(raw)
        if name in _DERIVED:
            out.append((raw.strip(), None, 1.0))
            continue
        if name not in _COLUMNS:
            raise ValueError(f"{where}: {_unknown(raw, i)}")
        quantity, factor = _COLUMNS[name]
        if quantity in {q for _, q, _ in out}:
            raise ValueError(f"{where}: column {raw!r} repeats the {quantity} column")
        out.append((raw.strip(), quantity, factor))
    missing = [q for q in _REQUIRED if q not in {q for _, q, _ in out}]
    if missing:
        what = " (the stiffness |K*|)" if missing[0] == "magnitude" else ""
        raise ValueError(f"{where}: no {missing[0]} column{what}: give {_forms(missing[0])}")
    return out


def read_stiffness_csv(path) -> StiffnessTable:
    """Read a measured dynamic-stiffness table (CSV, units in the header) into SI units.

    Columns: ``freq_hz`` (> 0); ``amplitude_mm`` or ``amplitude_m`` (zero-to-peak, 0 for the
    small-amplitude limit); ``stiffness_n_per_mm`` or ``stiffness_n_per_m`` (|K*|, first
    harmonic); ``loss_angle_deg``; optionally ``pressure_kpa`` or ``pressure_pa`` (first
    harmonic of the chamber pressure). The model columns a computed result writes
    (``min_pressure_kpa``, ``cavitation``) are accepted and not read, so a result's ``to_csv``
    reads back. Names are case-insensitive, and the unit may stand in brackets:
    ``freq [Hz]``, ``amplitude (mm)``, ``stiffness [N/mm]``, ``loss angle [deg]`` (or
    ``[°]``), ``pressure [kPa]`` read as the columns above. Blank lines, lines starting with
    ``#`` and rows of empty cells are skipped; a byte-order mark (a spreadsheet's "CSV
    UTF-8") and empty cells at the end of the header, with the cells under them (a comma at
    the end of every line), are ignored.

    Parameters
    ----------
    path : str or Path
        The CSV file (UTF-8, with or without a byte-order mark).

    Returns
    -------
    StiffnessTable
        Hz, m, N/m, degrees, Pa.

    Raises
    ------
    ValueError
        Naming the file, and the row (line number) and column where there is one: an unknown
        column (listing the accepted ones: a column of other data, ``temperature_c``, is an
        error so that a misspelt name does not pass unread), a column without its unit or with
        a unit not converted, a missing or repeated quantity (naming its accepted columns), a
        value that is not a number, not finite or negative, a frequency that is not > 0, a row
        of the wrong length, an empty table.

    Warns
    -----
    UserWarning
        A stiffness column outside the plausible |K*| of a mount (naming the other unit when
        it explains the values: N/mm written as N/m); a loss-angle column of negative values
        only (a flipped sign convention: a passive mount's loss angle is > 0).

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
    # a byte-order mark (Excel) is dropped; a file over MAX_TABLE_BYTES is refused
    text = read_limited(path, MAX_TABLE_BYTES, "stiffness table", encoding="utf-8-sig")
    lines = [
        (i, line)
        for i, line in enumerate(text.splitlines(), start=1)
        if line.strip() and not line.lstrip().startswith("#")
    ]
    if not lines:
        raise ValueError(f"{where}: empty file, no header")
    cells = _cells(lines, where)
    fields = cells.notna().sum(axis=1).to_numpy()  # a row's cells; missing ones are NaN
    cells = cells.fillna("")
    head = [str(c) for c in cells.iloc[0, : fields[0]]]
    width = len(head)  # the header's cells, with empty ones at its end (a trailing comma)
    while head and not head[-1].strip():
        head = head[:-1]
    columns = _header(head, where)
    n = len(columns)
    body = cells.iloc[1:].apply(lambda c: c.str.strip())
    kept = body.ne("").any(axis=1).to_numpy()  # a row of separators only: an empty row
    lineno = np.array([i for i, _ in lines[1:]])[kept]
    body, fields = body[kept], fields[1:][kept]
    extra = body.iloc[:, n:].ne("").to_numpy()  # values under empty header cells
    wrong = (fields < n) | (fields > max(n, width)) | extra.any(axis=1)
    if wrong.any():
        k = int(np.argmax(wrong))  # the first wrong row
        if not n <= fields[k] <= max(n, width):
            raise ValueError(f"{where}: row {lineno[k]}: {fields[k]} fields, header has {n}")
        cell = body.iloc[k, n + int(np.argmax(extra[k]))]
        raise ValueError(
            f"{where}: row {lineno[k]}: a value {cell!r} under an empty header cell (the "
            f"header names {n} columns)"
        )
    if body.empty:
        raise ValueError(f"{where}: no data rows")
    read = [(j, *c) for j, c in enumerate(columns) if c[1] is not None]
    numbers = body.iloc[:, [j for j, *_ in read]].apply(pd.to_numeric, errors="coerce")
    values = numbers.to_numpy(float)
    ok = np.isfinite(values)
    for col, (_, _, quantity, _) in enumerate(read):
        v = np.where(ok[:, col], values[:, col], 1.0)
        ok[:, col] &= v > 0 if quantity == "freq" else (v >= 0) | (quantity == "loss_angle")
    if not ok.all():
        k, col = np.argwhere(~ok)[0]  # the first bad cell, row by row
        j, name, quantity, _ = read[col]
        text = body.iloc[k, j]
        _number(text, int(lineno[k]), name, where, quantity)  # raises, naming the cell
        raise ValueError(f"{where}: row {lineno[k]}, column {name!r}: not a number: {text!r}")
    table = {q: values[:, col] * factor for col, (_, _, q, factor) in enumerate(read)}
    for name, quantity, factor in columns:
        if quantity == "magnitude":
            _hint_stiffness_unit(where, name, table[quantity], factor)
        if quantity == "loss_angle":
            _hint_loss_sign(where, name, table[quantity])
    return StiffnessTable(**table, source=path.name)


def _hint_loss_sign(where: str, column: str, angle) -> None:
    """Warn when every loss angle is negative: a passive mount dissipates energy, so its
    force leads its displacement (loss angle > 0); all below zero is a flipped sign."""
    angle = np.asarray(angle, float)
    if angle.size == 0 or not (angle <= 0).all() or not (angle < 0).any():
        return
    warnings.warn(
        f"{where}: column {column!r} holds only negative loss angles ({angle.min():g} to "
        f"{angle.max():g} deg); a passive mount dissipates energy, so its force leads the "
        "displacement and the loss angle is > 0: the sign convention is likely flipped "
        "(the phase of displacement over force, or a lag counted as negative); negate the "
        "column",
        UserWarning,
        stacklevel=3,
    )


_PLAUSIBLE_STIFFNESS = specs(HydraulicMount)["k_rubber"].plausible
"""Plausible |K*| of an engine mount, N/m: the range of its rubber's stiffness field."""


def _hint_stiffness_unit(where: str, column: str, magnitude, factor: float) -> None:
    """Warn when a stiffness column's values lie outside the plausible |K*| of a mount,
    naming the column, its unit and the other unit when that one makes them plausible."""
    low, high = _PLAUSIBLE_STIFFNESS
    k = magnitude[magnitude > 0]
    if k.size == 0 or (k.min() >= low and k.max() <= high):
        return
    unit = "N/mm" if factor == 1e3 else "N/m"
    other, scale = ("N/m", 1e-3) if unit == "N/mm" else ("N/mm", 1e3)
    bad = float(k.max() if k.max() > high else k.min())
    fits = low <= k.min() * scale and k.max() * scale <= high
    likely = f"; it looks like {other} (a column stiffness_{_SUFFIX[other]})" if fits else ""
    si = f" = {bad:g} N/m" if unit != "N/m" else ""
    warnings.warn(
        f"{where}: column {column!r} holds |K*| = {bad / factor:g} {unit}{si}, outside the "
        f"plausible {low:g}-{high:g} N/m of an engine mount{likely}",
        UserWarning,
        stacklevel=3,
    )


_SUFFIX = {"N/m": "n_per_m", "N/mm": "n_per_mm"}


def _cells(lines, where: str) -> pd.DataFrame:
    """The cells of the kept lines as text, one row per line (``pandas.read_csv``, quoted
    fields as in any CSV); a row's missing cells at its end are NaN, empty ones ``""``."""
    text = "\n".join(line for _, line in lines)
    widest = max(line.count(",") for _, line in lines) + 1  # at least the most fields of a row
    try:
        cells = pd.read_csv(
            io.StringIO(text),
            header=None,
            names=range(widest),
            dtype=str,
            keep_default_na=False,
            skip_blank_lines=False,
            engine="python",  # the C engine pads missing cells with "" and hides a short row
        )
    except (pd.errors.ParserError, ValueError) as exc:
        raise ValueError(f"{where}: not a CSV table: {exc}") from None
    if len(cells) != len(lines):
        raise ValueError(f"{where}: a quoted field spans lines; write each row on one line")
    return cells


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
    columns = {
        "freq_hz": table.freq,
        "amplitude_mm": table.amplitude * 1e3,
        "stiffness_n_per_mm": table.magnitude * 1e-3,
        "loss_angle_deg": table.loss_angle,
    }
    if table.pressure is not None:
        columns["pressure_kpa"] = table.pressure * 1e-3
    return write_csv(path, pd.DataFrame(columns))  # a temporary file, then os.replace
