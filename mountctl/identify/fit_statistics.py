"""The statistics of a least-squares fit in log-parameters theta = ln p.

The covariance of theta is s^2 (J^T J)^-1 with s^2 = RSS / (n - p) (n residuals, p
parameters); the 95 % intervals are exp(theta +- t sigma), Student's t with n - p degrees of
freedom. Directions whose singular value of J is below 1e-6 of the largest cannot be fixed by
the data: the parameters that take part in them are unidentifiable and get no interval
((0, inf)). A parameter that ends on a bound (closer than 1e-6 of ln(high / low)) is no
stationary point of the least squares: it is warned about (:class:`BoundWarning`), gets a NaN
interval, and the others' statistics are those with it held fixed (p counts the others only).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
from scipy import stats

__all__ = ["BoundWarning", "at_bound", "held_statistics"]

_RANK_TOL = 1e-6  # singular values below this fraction of the largest: unidentifiable
_BOUND_TOL = 1e-6  # closer to a bound than this fraction of ln(high / low): on the bound


class BoundWarning(UserWarning):
    """A fitted parameter ended on one of its bounds: the data ask for a value beyond it."""


def _statistics(names, theta, jac, residuals):
    n, p = jac.shape
    rss = float(residuals @ residuals)
    dof = n - p
    if dof <= 0:
        raise ValueError(f"{n} residuals are too few for {p} parameters")
    s2 = rss / dof
    _, sv, vt = np.linalg.svd(jac, full_matrices=False)
    weak = sv < _RANK_TOL * sv[0]
    bad = sorted(
        {names[i] for k in np.flatnonzero(weak) for i in np.flatnonzero(abs(vt[k]) > 0.1)}
    )
    keep = ~weak
    cov_theta = s2 * (vt[keep].T / sv[keep] ** 2) @ vt[keep]
    values = np.exp(theta)
    cov = cov_theta * np.outer(values, values)
    idx = [names.index(b) for b in bad]
    cov[idx, :] = np.nan
    cov[:, idx] = np.nan
    sigma = np.sqrt(np.diag(cov_theta))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov_theta / np.outer(sigma, sigma)
    corr[idx, :] = np.nan
    corr[:, idx] = np.nan
    t = float(stats.t.ppf(0.975, dof))
    intervals = {}
    for i, name in enumerate(names):
        if name in bad:
            intervals[name] = (0.0, math.inf)
        else:
            intervals[name] = (
                float(values[i] * math.exp(-t * sigma[i])),
                float(values[i] * math.exp(t * sigma[i])),
            )
    return cov, intervals, corr, sv, tuple(bad), rss


def at_bound(names, sol, lo, hi):
    """Indices of the parameters on a bound, each warned about with a :class:`BoundWarning`.

    Parameters
    ----------
    names : sequence of str
        The fitted fields.
    sol : scipy.optimize.OptimizeResult
        The result of :func:`scipy.optimize.least_squares` (``x`` and ``active_mask``), in
        ln p.
    lo, hi : ndarray
        Bounds of ln p.

    Returns
    -------
    list of int
        Indices of the parameters closer to a bound than 1e-6 of ln(high / low) (1e-6 in
        ln p where a bound is infinite), or flagged active by the iteration.
    """
    at = []
    for i, name in enumerate(names):
        # 1e-6 of the range in ln p; a one-sided (infinite) range: 1e-6 in ln p
        span = hi[i] - lo[i]
        tol = _BOUND_TOL * (span if math.isfinite(span) else 1.0)
        side = None
        if sol.active_mask[i] < 0 or sol.x[i] - lo[i] <= tol:
            side, bound = "lower", math.exp(lo[i])
        elif sol.active_mask[i] > 0 or hi[i] - sol.x[i] <= tol:
            side, bound = "upper", math.exp(hi[i])
        if side is None:
            continue
        at.append(i)
        warnings.warn(
            f"fit_mount: {name} = {math.exp(sol.x[i]):.6g} sits on its {side} bound "
            f"{bound:.6g} (the data ask for a value beyond it); its 95 % interval is not "
            "given (NaN) and the other parameters' statistics hold it fixed there",
            BoundWarning,
            stacklevel=3,
        )
    return at


def held_statistics(names, sol, at):
    """The statistics of the parameters off their bounds, with those at ``at`` held fixed.

    Parameters
    ----------
    names : list of str
        The fitted fields.
    sol : scipy.optimize.OptimizeResult
        The result of :func:`scipy.optimize.least_squares` (``x``, ``jac``, ``fun``), in ln p.
    at : sequence of int
        Indices of the parameters on a bound (:func:`at_bound`).

    Returns
    -------
    covariance : ndarray (p, p)
        SI units squared; NaN rows for the unidentifiable parameters and those at a bound.
    intervals : dict
        name -> 95 % (low, high), SI units; (0, inf) unidentifiable, (NaN, NaN) at a bound.
    correlation : ndarray (p, p)
        NaN rows as ``covariance``.
    singular_values : ndarray
        Of the Jacobian's columns of the parameters off their bounds, descending.
    unidentifiable : tuple of str
        Parameters in the directions the data cannot fix.
    rss : float
        Residual sum of squares.
    """
    p = len(names)
    if not at:
        return _statistics(names, sol.x, sol.jac, sol.fun)
    off = [i for i in range(p) if i not in at]
    nan = np.full((p, p), np.nan)
    cov, corr = nan.copy(), nan.copy()
    intervals = {names[i]: (math.nan, math.nan) for i in at}
    if not off:
        return cov, intervals, corr, np.empty(0), (), float(sol.fun @ sol.fun)
    sub = [names[i] for i in off]
    c, iv, r, sv, bad, rss = _statistics(sub, sol.x[off], sol.jac[:, off], sol.fun)
    cov[np.ix_(off, off)] = c
    corr[np.ix_(off, off)] = r
    intervals.update(iv)
    return cov, {n: intervals[n] for n in names}, corr, sv, bad, rss
