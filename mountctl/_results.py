"""What every single-mount result shares: the ``.plot``/``.to_csv``/``repr`` protocol, the
CSV writer they call and the small helpers of the results' one-screen reprs and FRD exports."""

from __future__ import annotations

import pathlib

import control as ct
import numpy as np

from ._atomic import write_csv

__all__ = ["write_csv"]


class _Result:
    """What every result does: ``.plot(...)`` (its ``*_plot`` twin), ``.to_csv(path)`` and a
    one-screen ``repr`` (subclasses give ``_plotter``, ``_columns()`` and ``_summary()``)."""

    _plotter = None

    def plot(self, *args, **kwargs):
        """Draw with the result's plot twin (same options); returns its Axes."""
        return type(self)._plotter(self, *args, **kwargs)

    def to_csv(self, path) -> pathlib.Path:
        """Write a tidy CSV, one row per point, units in the column names; returns the path.

        Written to a temporary file beside ``path`` and moved into place (``os.replace``) by
        :func:`mountctl._atomic.write_csv`, the one CSV writer of the package.
        """
        return write_csv(path, self._columns())

    def __repr__(self) -> str:
        return f"{type(self).__name__}(" + ",\n    ".join(self._summary()) + ")"


def _friction(self):
    return getattr(self.mount, "friction", None)


def span(values, unit: str, scale: float = 1.0) -> str:
    """``"n points, lo-hi unit"`` of an array (SI times ``scale``), for a one-screen repr."""
    v = np.asarray(values, dtype=float).ravel() * scale
    if v.size <= 1:
        return f"{v[0]:.4g} {unit}".strip() if v.size else "none"
    return f"{v.size} points, {np.nanmin(v):.4g}-{np.nanmax(v):.4g} {unit}".strip()


def frd(response, omega, inputs, outputs, name):
    """A ``control.FrequencyResponseData`` of ``response`` on ``omega`` (rad/s)."""
    return ct.frd(
        np.asarray(response), np.asarray(omega), inputs=inputs, outputs=outputs, name=name
    )
