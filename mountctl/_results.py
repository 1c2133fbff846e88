"""What every single-mount result shares: the ``.plot``/``.to_csv``/``repr`` protocol, the
CSV writer they call and the small helpers of the results' one-screen reprs, warnings and FRD
exports."""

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


def short(value: float) -> str:
    """A number to three significant figures, without an exponent (``"197"``, ``"6120"``,
    ``"15.5"``): the ends of a run in a warning."""
    return np.format_float_positional(
        float(value), precision=3, unique=False, fractional=False, trim="-"
    )


def runs(values, mask, unit: str) -> list[str]:
    """The runs of neighbouring points of a grid where ``mask`` holds, as text.

    Parameters
    ----------
    values : array_like (n,)
        The grid (frequencies, speeds), in the unit of the text.
    mask : array_like of bool (n,)
        Where the points pass.
    unit : str
        The grid's unit.

    Returns
    -------
    list of str
        One entry per run, ``"197-296 rpm"`` (``"450 rpm"`` for a run of one point), its
        ends to three significant figures (:func:`short`).

    Examples
    --------
    >>> runs([100.0, 196.99, 246.5, 296.2, 400.0, 450.0], [0, 1, 1, 1, 0, 1], "rpm")
    ['197-296 rpm', '450 rpm']
    """
    return [
        short(lo) + (f"-{short(hi)}" if hi != lo else "") + f" {unit}"
        for lo, hi in run_bounds(values, mask)
    ]


def run_bounds(values, mask) -> list[tuple[float, float]]:
    """The runs of neighbouring points of a grid where ``mask`` holds, each as its first and
    last value.

    Parameters
    ----------
    values : array_like (n,)
        The grid, increasing (any unit).
    mask : array_like of bool (n,)
        Where the points pass.

    Returns
    -------
    list of (float, float)
        One (first, last) per run, in the unit of ``values``.

    Examples
    --------
    >>> run_bounds([1.0, 2.0, 3.0, 4.0, 5.0], [True, True, False, True, False])
    [(1.0, 2.0), (4.0, 4.0)]
    """
    v = np.asarray(values, dtype=float)
    row = np.asarray(mask, dtype=bool).astype(int)
    edges = np.flatnonzero(np.diff(np.concatenate([[0], row, [0]])))
    return [
        (float(v[lo]), float(v[hi])) for lo, hi in zip(edges[::2], edges[1::2] - 1, strict=True)
    ]


def auto_harmonics(result) -> tuple[int, int] | None:
    """The smallest and largest H of a result whose points raised their own H
    (``harmonics="auto"``: a ``truncation`` measured and ``point_harmonics``), else None."""
    per_point = getattr(result, "point_harmonics", None)
    if per_point is None or getattr(result, "truncation", None) is None:
        return None
    return int(np.min(per_point)), int(np.max(per_point))


def harmonics_text(result) -> str:
    """``"harmonics=7"``, or ``"harmonics auto (3-9)"`` for a result whose points raised
    their own H (:func:`auto_harmonics`), for a one-screen repr."""
    span = auto_harmonics(result)
    if span is None:
        return f"harmonics={result.harmonics}"
    lo, hi = span
    return f"harmonics auto ({lo})" if lo == hi else f"harmonics auto ({lo}-{hi})"


def orbit_summary(result) -> list[str]:
    """``["unstable periodic orbits 2 (largest multiplier 1.31)"]`` for a result with its
    Floquet multipliers (``floquet_multipliers``, ``stable``, ``max_multiplier``), ``[]``
    without them, for a one-screen repr."""
    if result.floquet_multipliers is None:
        return []
    top = np.nanmax(result.max_multiplier, initial=0.0)
    return [
        f"unstable periodic orbits {int((~result.stable).sum())} (largest multiplier {top:.3g})"
    ]


def frd(response, omega, inputs, outputs, name):
    """A ``control.FrequencyResponseData`` of ``response`` on ``omega`` (rad/s)."""
    return ct.frd(
        np.asarray(response), np.asarray(omega), inputs=inputs, outputs=outputs, name=name
    )
