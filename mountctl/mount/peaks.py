"""The loss-angle peak of samples on a frequency grid, located only inside the grid.

A maximum is refined by the parabola through the largest sample and its two neighbours; the
refinement never leaves the grid (its shift is at most one step, toward the larger
neighbour). A largest sample at the first or last grid point is no located peak: the loss
angle still rises there, so the peak lies outside the grid (frequency NaN, see
:func:`grid_peak`). :func:`search_peak` then widens the search.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["check_band", "grid_peak", "parabola", "search_peak", "wide_peak"]

_WIDE_LOW = 0.1  # lowest frequency of a widened search, Hz
_WIDE_FACTOR = 8.0  # a widened search reaches this many times the target frequency
_WIDE_POINTS = 241  # geometric grid of the widened search (3.3 % steps over 0.1-80 Hz)


def check_band(band_name, band, points_name, points):
    """Raise a ValueError naming the field unless 0 < low < high (finite, Hz) and points >= 3.

    Parameters
    ----------
    band_name : str
        Name of the band in the message.
    band : tuple of float
        (low, high), Hz.
    points_name : str
        Name of the number of points in the message.
    points : int
        Frequencies on the band.
    """
    try:
        low, high = (float(b) for b in band)
    except (TypeError, ValueError):
        raise ValueError(f"{band_name} must be (low, high) in Hz, got {band!r}") from None
    if not (math.isfinite(high) and 0 < low < high):
        raise ValueError(f"{band_name} must satisfy 0 < low < high (finite, Hz), got {band!r}")
    try:
        whole = not isinstance(points, bool) and int(points) == points >= 3
    except (TypeError, ValueError, OverflowError):
        whole = False
    if not whole:
        raise ValueError(f"{points_name} must be an integer >= 3, got {points!r}")


def parabola(ang):
    """The three-point parabola at the largest of the samples ``ang``.

    Parameters
    ----------
    ang : array_like (n,)
        Samples on an even grid (n >= 3).

    Returns
    -------
    j : int
        Index of the largest sample.
    i : int
        Middle index of the three points (``j`` clipped to 1 .. n - 2).
    shift : float
        The parabola's vertex from ``i``, grid steps, clipped to [-1, 1] (+-1: the largest of
        the three samples is an end point and the value is that sample).
    top : float
        The parabola's largest value on [i - 1, i + 1] (same unit as ``ang``).
    """
    ang = np.asarray(ang, dtype=float)
    if ang.size < 3:
        raise ValueError(f"a peak needs at least 3 samples, got {ang.size}")
    bad = np.flatnonzero(~np.isfinite(ang))
    if bad.size:
        raise ValueError(f"loss angle sample {int(bad[0])} is {float(ang[bad[0]])}: no peak of it")
    j = int(np.argmax(ang))
    i = min(max(j, 1), ang.size - 2)
    y0, y1, y2 = ang[i - 1 : i + 2]
    den = y0 - 2 * y1 + y2
    shift = 0.5 * (y0 - y2) / den if den < 0 else float(j - i)
    if abs(shift) >= 1.0:
        shift = math.copysign(1.0, shift)
        return j, i, shift, float(ang[i + int(shift)])
    return j, i, float(shift), float(y1 - 0.25 * (y0 - y2) * shift)


def grid_peak(f, ang):
    """The parabola-refined peak of samples ``ang`` on the even grid ``f``.

    Parameters
    ----------
    f : ndarray (n,)
        Even grid, Hz (n >= 3).
    ang : ndarray (n,)
        Loss angle on ``f``, degrees.

    Returns
    -------
    freq : float
        Frequency of the peak, Hz, inside [f[0], f[-1]]; NaN when the largest sample is the
        first or last (the peak lies outside the grid).
    top : float
        The largest value of the refined samples on the grid, degrees (the end sample when the
        peak lies outside).
    """
    j, i, shift, top = parabola(ang)
    if j in (0, len(f) - 1):
        return math.nan, top
    return float(f[i] + shift * (f[1] - f[0])), top


def search_peak(angle, low, high, freq, step=0.01):
    """The loss-angle peak on a dense grid over [low, high], widened when it lies outside.

    When the largest sample is an end of the band, a geometric grid of 241 points over
    [0.1 Hz, 8 ``freq``] finds the largest loss angle, and a dense grid between its neighbours
    refines it.

    Parameters
    ----------
    angle : callable
        ``angle(f) -> loss angle (deg)`` at the frequencies ``f`` (Hz).
    low, high : float
        Band searched first, Hz.
    freq : float
        Target frequency, Hz (sets the widened band).
    step : float
        Step of the dense grids, Hz.

    Returns
    -------
    peak : float
        Frequency of the peak, Hz; NaN when none lies inside the widened band either.
    band : tuple of float
        The band the peak was found in (or last searched), Hz.
    """
    f = np.arange(low, high, step)
    peak, _ = grid_peak(f, angle(f))
    if math.isfinite(peak):
        return peak, (float(low), float(high))
    band = (_WIDE_LOW, _WIDE_FACTOR * float(freq))
    return wide_peak(angle, *band, step=step), band


def wide_peak(angle, low, high, step=0.01) -> float:
    """The loss-angle peak over a wide band [low, high]: the largest of a geometric grid of 241
    points, refined on a dense grid between its neighbours.

    Parameters
    ----------
    angle : callable
        ``angle(f) -> loss angle (deg)`` at the frequencies ``f`` (Hz).
    low, high : float
        The band, Hz (0 < low < high).
    step : float
        Step of the dense grid, Hz.

    Returns
    -------
    float
        Frequency of the peak, Hz; NaN when the largest sample is an end of the band.
    """
    g = np.geomspace(low, high, _WIDE_POINTS)
    j = int(np.argmax(angle(g)))
    if j in (0, g.size - 1):
        return math.nan
    f = np.linspace(g[j - 1], g[j + 1], max(5, math.ceil((g[j + 1] - g[j - 1]) / step) + 1))
    return grid_peak(f, angle(f))[0]
