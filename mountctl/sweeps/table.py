"""The tidy result of a sweep: a pandas DataFrame, one row per design, columns by name.

The columns are the design's ``index`` and ``key`` (a hash of the design), the numeric inputs
that vary across the designs (a parameter set's field with its unit: ``track_length_m``), the
outputs of the swept function (NaN in a failed row) and
``error`` ("" when none). ``DataFrame.attrs`` says how the sweep ran: ``chunk_size``,
``task_overhead`` (s), ``design_time`` (s) and ``overhead_share``.
:func:`mountctl._atomic.write_csv` writes it atomically.
"""

from __future__ import annotations

import dataclasses
import numbers

import numpy as np
import pandas as pd

from .._fields import specs, unit_suffix

__all__ = ["design_inputs", "sweep_frame"]


def _column(cls, name: str) -> str:
    """The column of a design field: its name and the unit of its field spec, if any
    (``track_length_m``, ``k_bulge_n_per_m``)."""
    try:
        unit = specs(cls)[name].unit
    except (ValueError, KeyError):
        return name
    suffix = unit_suffix(unit)
    return f"{name}_{suffix}" if suffix else name


def _numbers(design) -> dict:
    """The numeric fields of a design (a dataclass or a dict), by column name."""
    if dataclasses.is_dataclass(design):
        items = (
            (_column(type(design), f.name), getattr(design, f.name))
            for f in dataclasses.fields(design)
        )
    elif isinstance(design, dict):
        items = design.items()
    else:
        return {}
    return {
        str(k): float(v)
        for k, v in items
        if isinstance(v, numbers.Real) and not isinstance(v, bool)
    }


def design_inputs(designs) -> dict:
    """column -> array of the numeric inputs that vary across ``designs`` (all, for one).

    Parameters
    ----------
    designs : sequence
        Dataclass instances (their number fields, each column named with the unit of its
        field spec: ``track_length_m``, ``k_bulge_n_per_m``) or dicts (by key).

    Returns
    -------
    dict
    """
    rows = [_numbers(d) for d in designs]
    names = [n for n in (rows[0] if rows else {}) if all(n in r for r in rows)]
    out = {}
    for n in names:
        v = np.array([r[n] for r in rows])
        if len(rows) == 1 or np.ptp(v) > 0:
            out[n] = v
    return out


def _output_column(values):
    """One output's column: text ("" where missing), whole numbers (``Int64``, missing as
    ``<NA>``) when the outputs are ints, else floats (NaN where missing)."""
    given = [v for v in values if v is not None]
    if any(isinstance(v, str) for v in given):
        return np.array(["" if v is None else str(v) for v in values], dtype=object)
    whole = any(isinstance(v, int) for v in given) and all(
        isinstance(v, int) or float(v).is_integer() for v in given
    )
    if whole:  # a journal written before ints were kept holds them as floats
        return pd.array([None if v is None else int(v) for v in values], dtype="Int64")
    return np.array([np.nan if v is None else v for v in values], float)


def sweep_frame(rows, inputs, *, chunk_size=1, task_overhead=0.0, design_time=0.0):
    """The table of a sweep: one row per design, columns by name, how it ran in ``.attrs``.

    Parameters
    ----------
    rows : list of dict
        One per design, in order: ``index``, ``key`` (the design hash), the outputs and
        ``error`` ("" when none).
    inputs : dict
        name -> array of the inputs that vary (:func:`design_inputs`).
    chunk_size : int
        Designs per task.
    task_overhead : float
        Measured round trip of an empty task, s (0 for the serial run).
    design_time : float
        Time of the first design in this process, s.

    Returns
    -------
    pandas.DataFrame
        Columns ``index``, ``key``, the inputs, the outputs (floats, NaN where a row lacks
        one: a failed design; whole numbers as ``Int64``, missing as ``<NA>``; text, ""
        where missing) and ``error``; ``.attrs`` holds ``chunk_size``, ``task_overhead``,
        ``design_time`` and ``overhead_share`` (the per-task overhead over the work of one
        chunk).

    Examples
    --------
    >>> rows = [{"index": 0, "key": "a", "y": 1.0, "error": ""},
    ...         {"index": 1, "key": "b", "error": "ValueError: no"}]
    >>> t = sweep_frame(rows, {"x": [0.0, 1.0]})
    >>> list(t.columns), t["y"].isna().tolist(), t.attrs["chunk_size"]
    (['index', 'key', 'x', 'y', 'error'], [False, True], 1)
    """
    fixed = ("index", "key", "error")
    outputs = []
    for r in rows:
        outputs += [k for k in r if k not in fixed and k not in outputs]
    cols = {
        "index": np.array([r["index"] for r in rows], int),
        "key": np.array([r["key"] for r in rows], dtype=object),
    }
    cols |= {n: np.asarray(v, float) for n, v in inputs.items() if n not in outputs}
    cols |= {n: _output_column([r.get(n) for r in rows]) for n in outputs}
    cols["error"] = np.array([r["error"] for r in rows], dtype=object)
    table = pd.DataFrame(cols)
    work = chunk_size * design_time
    table.attrs = {
        "chunk_size": chunk_size,
        "task_overhead": task_overhead,
        "design_time": design_time,
        "overhead_share": task_overhead / work if work > 0 else 0.0,
    }
    return table
