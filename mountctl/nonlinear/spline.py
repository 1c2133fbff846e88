"""The not-a-knot cubic spline of ``scipy.interpolate.CubicSpline`` in NumPy, to the last bit.

The describing-function tables (:mod:`mountctl.nonlinear.describing`) are cubic splines in
log V. ``scipy.interpolate`` costs about a second to import (it loads scipy.optimize,
scipy.special, scipy.sparse and scipy.spatial), more than the harmonic-balance map it serves, so
this module builds the same spline with the same arithmetic: the slopes s_i at the knots from
the tridiagonal system of C2 continuity with not-a-knot ends (third derivative continuous at the
second and the second-to-last knot),

.. math::

    h_i s_{i-1} + 2 (h_{i-1} + h_i) s_i + h_{i-1} s_{i+1}
    = 3 (h_i m_{i-1} + h_{i-1} m_i),\\quad m_i = (y_{i+1} - y_i) / h_i,

solved by Gaussian elimination with partial pivoting in the operation order of LAPACK's
``dgtsv`` (what ``scipy.linalg.solve_banded`` calls for a tridiagonal matrix), then the cubic
Hermite pieces ``c[0] t^3 + c[1] t^2 + c[2] t + c[3]``, t = x - x_i, evaluated as the power sum
of ``scipy.interpolate.PPoly`` (extrapolating with the end pieces).
"""

from __future__ import annotations

import numpy as np

__all__ = ["CubicSpline"]


class CubicSpline:
    """Not-a-knot cubic spline through (x_i, y_i), as ``scipy.interpolate.CubicSpline``.

    Parameters
    ----------
    x : array_like
        Knots, strictly increasing, at least 4 (units of the abscissa).
    y : array_like
        Real values at the knots, same length (units of the ordinate).

    Attributes
    ----------
    x : ndarray
        The knots, shape (n,).
    c : ndarray
        Piece coefficients, shape (4, n - 1): on [x_i, x_{i+1}] the spline is
        ``((c[0, i] t + c[1, i]) t + c[2, i]) t + c[3, i]`` with t = x - x_i.

    Examples
    --------
    A cubic is reproduced exactly (not-a-knot ends):

    >>> spl = CubicSpline([0.0, 1.0, 2.0, 3.0, 4.0], [0.0, 1.0, 8.0, 27.0, 64.0])
    >>> float(spl(2.5)), spl.c.shape
    (15.625, (4, 4))
    """

    def __init__(self, x, y):
        x = np.array(x, dtype=float)
        y = np.array(y, dtype=float)
        if x.ndim != 1 or x.size < 4:
            raise ValueError(f"x must be 1-D with at least 4 knots, got shape {x.shape}")
        if y.shape != x.shape:
            raise ValueError(f"y must have the shape of x {x.shape}, got {y.shape}")
        dx = np.diff(x)
        if not np.all(dx > 0):
            raise ValueError("x must be strictly increasing")
        if not np.all(np.isfinite(y)):
            raise ValueError(f"y is not finite at x = {float(x[~np.isfinite(y)][0])!r}")
        slope = np.diff(y) / dx
        n = x.size
        # the banded rows of CubicSpline: upper du, diagonal d, lower dl, right side b
        d = np.zeros(n)
        du = np.zeros(n - 1)
        dl = np.zeros(n - 1)
        b = np.empty(n)
        d[1:-1] = 2 * (dx[:-1] + dx[1:])
        du[1:] = dx[:-1]
        dl[:-1] = dx[1:]
        b[1:-1] = 3 * (dx[1:] * slope[:-1] + dx[:-1] * slope[1:])
        d[0] = dx[1]
        du[0] = x[2] - x[0]
        w = x[2] - x[0]
        b[0] = ((dx[0] + 2 * w) * dx[1] * slope[0] + dx[0] ** 2 * slope[1]) / w
        d[-1] = dx[-2]
        dl[-1] = x[-1] - x[-3]
        w = x[-1] - x[-3]
        b[-1] = (dx[-1] ** 2 * slope[-2] + (2 * w + dx[-1]) * dx[-2] * slope[-1]) / w
        s = np.array(_gtsv(dl.tolist(), d.tolist(), du.tolist(), b.tolist()))
        t = (s[:-1] + s[1:] - 2 * slope) / dx
        self.x = x
        self.c = np.stack((t / dx, (slope - s[:-1]) / dx - t, s[:-1], y[:-1]))

    def __call__(self, v):
        """The spline at ``v`` (array_like, the abscissa's units); the end pieces beyond."""
        v = np.asarray(v, dtype=float)
        x, c = self.x, self.c
        i = np.clip(np.searchsorted(x, v, side="right") - 1, 0, x.size - 2)
        t = v - x[i]
        # PPoly's order: c3 + c2 t + c1 t^2 + c0 t^3, the powers by repeated products
        z = t * t
        out = c[3, i] + c[2, i] * t
        out = out + c[1, i] * z
        return out + c[0, i] * (z * t)


def _gtsv(dl: list, d: list, du: list, b: list) -> list:
    """Solve the tridiagonal system (sub-, main, super-diagonal; right side) as LAPACK's
    dgtsv does for one right-hand side: elimination with row interchanges, then back
    substitution (the lists are overwritten)."""
    n = len(d)
    for i in range(n - 1):
        if abs(d[i]) >= abs(dl[i]):
            if d[i] == 0.0:
                raise ValueError("singular spline system")
            fact = dl[i] / d[i]
            d[i + 1] = d[i + 1] - fact * du[i]
            b[i + 1] = b[i + 1] - fact * b[i]
            dl[i] = 0.0
        else:  # interchange rows i and i + 1
            fact = d[i] / dl[i]
            d[i] = dl[i]
            temp = d[i + 1]
            d[i + 1] = du[i] - fact * temp
            if i < n - 2:
                dl[i] = du[i + 1]
                du[i + 1] = -fact * dl[i]
            else:
                dl[i] = 0.0
            du[i] = temp
            temp = b[i]
            b[i] = b[i + 1]
            b[i + 1] = temp - fact * b[i + 1]
    if d[n - 1] == 0.0:
        raise ValueError("singular spline system")
    b[n - 1] = b[n - 1] / d[n - 1]
    b[n - 2] = (b[n - 2] - du[n - 2] * b[n - 1]) / d[n - 2]
    for i in range(n - 3, -1, -1):
        b[i] = (b[i] - du[i] * b[i + 1] - dl[i] * b[i + 2]) / d[i]
    return b
