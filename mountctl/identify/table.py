"""The tidy result of a sweep: one row per design, columns read by name, written to CSV."""

from __future__ import annotations

import csv
import dataclasses
import numbers
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._atomic import write_atomic

__all__ = ["SweepTable", "design_inputs"]


def _numbers(design) -> dict:
    if dataclasses.is_dataclass(design):
        items = ((f.name, getattr(design, f.name)) for f in dataclasses.fields(design))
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
    """name -> array of the numeric inputs that vary across ``designs`` (all, for one design).

    Parameters
    ----------
    designs : sequence
        Dataclass instances (their number fields) or dicts.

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


@dataclass(frozen=True, eq=False)
class SweepTable:
    """One row per design: ``table["name"]`` is a column (an array).

    Parameters
    ----------
    columns : dict
        name -> ndarray, all of one length: ``index``, ``key`` (the design hash), the inputs
        that vary, the outputs (NaN in a failed row) and ``error`` ("" when none).
    chunk_size : int
        Designs per task.
    task_overhead : float
        Measured round trip of an empty task, s (0 for the serial run).
    design_time : float
        Time of the first design in this process, s.
    """

    columns: dict
    chunk_size: int = 1
    task_overhead: float = 0.0
    design_time: float = 0.0

    @classmethod
    def from_rows(cls, rows, inputs, **info) -> SweepTable:
        """Assemble from row dicts (index, key, outputs, error) and input columns.

        Parameters
        ----------
        rows : list of dict
            One per design, in order.
        inputs : dict
            name -> array of inputs.
        **info
            ``chunk_size``, ``task_overhead``, ``design_time``.

        Returns
        -------
        SweepTable
        """
        fixed = ("index", "key", "error")
        outputs = []
        for r in rows:
            outputs += [k for k in r if k not in fixed and k not in outputs]
        cols = {
            "index": np.array([r["index"] for r in rows], int),
            "key": np.array([r["key"] for r in rows], dtype=object),
        }
        for n, v in inputs.items():
            if n not in outputs:
                cols[n] = np.asarray(v, float)
        for n in outputs:
            cols[n] = np.array([r.get(n, np.nan) for r in rows], float)
        cols["error"] = np.array([r["error"] for r in rows], dtype=object)
        return cls(cols, **info)

    def __getitem__(self, name: str) -> np.ndarray:
        if name not in self.columns:
            raise KeyError(f"no column {name!r}; columns: {list(self.columns)}")
        return self.columns[name]

    def __len__(self) -> int:
        return len(self.columns["index"])

    @property
    def names(self) -> list:
        """Column names, in order."""
        return list(self.columns)

    @property
    def failed(self) -> np.ndarray:
        """Boolean mask of the rows whose design raised."""
        return self["error"] != ""

    @property
    def overhead_share(self) -> float:
        """Estimated per-task overhead over the work of one chunk."""
        work = self.chunk_size * self.design_time
        return self.task_overhead / work if work > 0 else 0.0

    def to_csv(self, path) -> Path:
        """Write the table as CSV, one row per design.

        Parameters
        ----------
        path : str or Path
            The file written.

        Returns
        -------
        Path
        """

        def write(tmp):
            with open(tmp, "w", newline="", encoding="utf-8") as fh:
                w = csv.writer(fh)
                w.writerow(self.names)
                for i in range(len(self)):
                    w.writerow(
                        [
                            repr(float(c[i])) if c.dtype.kind == "f" else str(c[i])
                            for c in self.columns.values()
                        ]
                    )

        return write_atomic(path, write)  # readers never see a half-written table
