"""The statistics of a least-squares fit in log-parameters theta = ln p.

The covariance of theta is s^2 (J^T J)^-1 with s^2 = RSS / (n - p) (n residuals, p parameters)
when all residuals scatter alike; a table's ln|K*| and loss-angle residuals scatter by amounts
of their own (a rig's 2 % of |K*| is not 0.02 rad of angle), so each block's variance is
estimated by itself and the covariance is the sandwich (J^T J)^-1 J^T S J (J^T J)^-1, S =
diag(s_b^2). The 95 % intervals are exp(theta +- t sigma), Student's t with n - p degrees of
freedom. Directions whose singular value of J is below 1e-6 of the largest cannot be fixed by
the data: the parameters that take part in them are unidentifiable and get no interval ((0,
inf)). A parameter that ends on a bound (closer than 1e-6 of ln(high / low)) is no stationary
point of the least squares: it is warned about (:class:`BoundWarning`), gets a NaN interval,
and the others' statistics are those with it held fixed (p counts the others only).

Beyond the statistics of the residual:

- the model's truncation: the parameters refitted at a higher number of harmonics H' move by
  d = ln p_H' - ln p_H; the interval's half-width in ln p is t sigma + |d| (a bound of the
  bias added to the random error, :func:`widen_intervals`). On noise-free data the residual
  is the truncation itself, so t sigma alone is overconfident;
- the misfit in the user's terms, the RMS of ln|K*| (about a relative error, given in % of
  |K*|) and of the loss angle (degrees), against the scatter of the data about a smooth curve
  (:func:`data_scatter`); a misfit more than twice that scatter is a model that does not
  describe the data (:class:`MisfitWarning`);
- the combinations that the data determine, from the right singular vectors of the Jacobian
  in ln p: a direction v with a large singular value fixes prod p_i^v_i, written as a
  monomial such as ``track_length / track_area`` (:func:`identifiable_combinations`).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
from scipy import stats

__all__ = [
    "BoundWarning",
    "MisfitWarning",
    "at_bound",
    "data_scatter",
    "held_statistics",
    "identifiable_combinations",
    "misfit",
    "widen_intervals",
]

_RANK_TOL = 1e-6  # singular values below this fraction of the largest: unidentifiable
_BOUND_TOL = 1e-6  # closer to a bound than this fraction of ln(high / low): on the bound


_EXPONENT_TOL = 0.1  # singular-vector components below this (of the largest) are left out


class BoundWarning(UserWarning):
    """A fitted parameter ended on one of its bounds: the data ask for a value beyond it."""


class MisfitWarning(UserWarning):
    """The fitted model misses the data by more than their scatter explains: the model (its
    laws or its fixed fields) does not describe the measured mount."""


def _covariance(jac, residuals, blocks):
    """The covariance of the least-squares theta when each block of residuals has a variance
    of its own (the sandwich (J^T J)^+ J^T S J (J^T J)^+, S = diag(s_b^2), s_b^2 = RSS_b /
    (n_b - p n_b / n)); one block: s^2 (J^T J)^+ with s^2 = RSS / (n - p). Returns the
    covariance, the singular values and right singular vectors of J, and the mask of its
    determined directions."""
    n, p = jac.shape
    _, sv, vt = np.linalg.svd(jac, full_matrices=False)
    keep = sv >= _RANK_TOL * sv[0]
    pinv = (vt[keep].T / sv[keep] ** 2) @ vt[keep]  # (J^T J)^+
    scale = np.empty(n)
    start = 0
    for size in (*blocks, n - sum(blocks)):
        if size <= 0:
            continue
        rows = slice(start, start + size)
        scale[rows] = float(residuals[rows] @ residuals[rows]) / (size - p * size / n)
        start += size
    meat = jac.T @ (scale[:, None] * jac)
    return pinv @ meat @ pinv, sv, vt, keep


def _statistics(names, theta, jac, residuals, blocks=()):
    n, p = jac.shape
    rss = float(residuals @ residuals)
    dof = n - p
    if dof <= 0:
        raise ValueError(f"{n} residuals are too few for {p} parameters")
    cov_theta, sv, vt, keep = _covariance(jac, residuals, blocks)
    weak = ~keep
    bad = sorted(
        {names[i] for k in np.flatnonzero(weak) for i in np.flatnonzero(abs(vt[k]) > 0.1)}
    )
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


def held_statistics(names, sol, at, blocks=()):
    """The statistics of the parameters off their bounds, with those at ``at`` held fixed.

    Parameters
    ----------
    names : list of str
        The fitted fields.
    sol : scipy.optimize.OptimizeResult
        The result of :func:`scipy.optimize.least_squares` (``x``, ``jac``, ``fun``), in ln p.
    at : sequence of int
        Indices of the parameters on a bound (:func:`at_bound`).
    blocks : sequence of int
        Sizes of the leading blocks of residuals whose scatter differs (the ln|K*| and the
        loss-angle residuals of a table: ``(n, n)``); the rest is one more block. Each block's
        variance is estimated on its own and the covariance is the sandwich of
        :func:`_covariance`; empty: one variance for all.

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
        return _statistics(names, sol.x, sol.jac, sol.fun, blocks)
    off = [i for i in range(p) if i not in at]
    nan = np.full((p, p), np.nan)
    cov, corr = nan.copy(), nan.copy()
    intervals = {names[i]: (math.nan, math.nan) for i in at}
    if not off:
        return cov, intervals, corr, np.empty(0), (), float(sol.fun @ sol.fun)
    sub = [names[i] for i in off]
    c, iv, r, sv, bad, rss = _statistics(sub, sol.x[off], sol.jac[:, off], sol.fun, blocks)
    cov[np.ix_(off, off)] = c
    corr[np.ix_(off, off)] = r
    intervals.update(iv)
    return cov, {n: intervals[n] for n in names}, corr, sv, bad, rss


def widen_intervals(names, theta, theta_high, intervals, skip=()):
    """The 95 % intervals widened by the truncation shift of each parameter.

    Parameters
    ----------
    names : sequence of str
        The fitted fields.
    theta, theta_high : ndarray
        ln p fitted at H and refitted at the higher H'.
    intervals : dict
        name -> statistical (low, high), SI units.
    skip : collection of str
        Parameters left as they are (unidentifiable or on a bound).

    Returns
    -------
    widened : dict
        name -> (low, high): exp(ln p -+ (t sigma + |d|)), SI units.
    shift : dict
        name -> d = ln p_H' - ln p_H (about the relative shift).
    exceeds : tuple of str
        The parameters whose |d| exceeds their statistical half-width t sigma.
    """
    widened, shift, exceeds = {}, {}, []
    for i, name in enumerate(names):
        d = float(theta_high[i] - theta[i])
        shift[name] = d
        low, high = intervals[name]
        if name in skip or not (math.isfinite(low) and math.isfinite(high) and low > 0):
            widened[name] = (low, high)
            continue
        half = 0.5 * math.log(high / low)
        if abs(d) > half:
            exceeds.append(name)
        w = half + abs(d)
        widened[name] = (math.exp(theta[i] - w), math.exp(theta[i] + w))
    return widened, shift, tuple(exceeds)


def misfit(residuals, n):
    """RMS misfit of |K*| (% , from ln|K*|) and of the loss angle (degrees).

    Parameters
    ----------
    residuals : ndarray
        Model minus measurement: ln|K*| (first n), loss angle in rad (next n), then any more.
    n : int
        Points of the table.

    Returns
    -------
    stiffness_percent, loss_angle_deg : float
        ``100 sqrt(mean(ln(|K*| / |K*|_meas)^2))`` and ``sqrt(mean((delta - delta_meas)^2))``
        in deg.
    """
    r = np.asarray(residuals, float)
    k = 100.0 * math.sqrt(float(np.mean(r[:n] ** 2)))
    d = math.degrees(math.sqrt(float(np.mean(r[n : 2 * n] ** 2))))
    return k, d


def data_scatter(freq, amplitude, log_magnitude, loss_angle_deg):
    """The scatter of a measured table about a smooth curve, per quantity.

    At each amplitude, along frequency, each inner point's deviation from the straight line
    through its two neighbours, e_i = y_i - (w_l y_(i-1) + w_r y_(i+1)), has the variance
    sigma^2 (1 + w_l^2 + w_r^2) for independent scatter sigma; a smooth curve adds its
    curvature, so the median of |e_i| / sqrt(1 + w_l^2 + w_r^2) (times 1.4826, the normal
    consistency factor) bounds sigma from above when the table resolves the curve.

    Parameters
    ----------
    freq, amplitude : ndarray
        Hz and m, one per point.
    log_magnitude : ndarray
        ln(|K*| / (N/m)).
    loss_angle_deg : ndarray
        Loss angle, degrees.

    Returns
    -------
    stiffness_percent, loss_angle_deg : float
        Scatter of |K*| (%) and of the loss angle (degrees); NaN when no amplitude has three
        distinct frequencies.
    """
    ek, ed = [], []
    for amp in np.unique(amplitude):
        rows = np.flatnonzero(amplitude == amp)
        f, order = np.unique(freq[rows], return_index=True)
        if f.size < 3:
            continue
        idx = rows[order]
        wr = (f[1:-1] - f[:-2]) / (f[2:] - f[:-2])
        wl = 1.0 - wr
        norm = np.sqrt(1.0 + wl**2 + wr**2)
        for y, out in ((log_magnitude[idx], ek), (loss_angle_deg[idx], ed)):
            out.extend(np.abs(y[1:-1] - wl * y[:-2] - wr * y[2:]) / norm)
    if not ek:
        return math.nan, math.nan
    return 100.0 * 1.4826 * float(np.median(ek)), 1.4826 * float(np.median(ed))


def _monomial(names, v):
    """A singular vector v (ln p) as a monomial ``a * b^0.5 / c``, components scaled so that
    the largest is 1, those below 0.1 left out, exponents rounded to 0.05."""
    v = np.asarray(v, float)
    v = v / v[np.argmax(np.abs(v))]
    v = np.where(np.abs(v) < _EXPONENT_TOL, 0.0, np.round(v / 0.05) * 0.05)
    num, den = [], []
    for name, e in zip(names, v, strict=True):
        if e == 0:
            continue
        power = "" if math.isclose(abs(e), 1.0) else f"^{abs(e):.3g}"
        (num if e > 0 else den).append(name + power)
    text = " * ".join(num) if num else "1"
    if den:
        text += " / " + (den[0] if len(den) == 1 else "(" + " * ".join(den) + ")")
    return text, v


def identifiable_combinations(names, jacobian, theta, residuals, weak=(), shift=None, blocks=()):
    """The monomials of the parameters that the data determine, with 95 % intervals.

    The group G holds the unidentifiable parameters (``weak``) and those correlated with
    another beyond |r| = 0.9. The right singular vectors v_k of the Jacobian's columns of G
    (d residuals / d ln p) are the directions the data fix best: the strongest
    |G| - max(1, number of undetermined directions) of them are named as monomials
    prod p_i^v_i (``track_length / track_area`` for a track whose ratio alone is fixed).
    Their variance is v^T C v with C the covariance of all the parameters (the pseudo-inverse
    over the determined directions; one variance per block of residuals, as
    :func:`held_statistics`), and the half-width of the interval adds |v . d| of the
    truncation shift d.

    Parameters
    ----------
    names : sequence of str
        The parameters of J's columns.
    jacobian : ndarray (n, p)
        d residuals / d ln p.
    theta : ndarray (p,)
        ln p.
    residuals : ndarray (n,)
        Residuals at theta.
    weak : collection of str
        Parameters that take part in an undetermined direction.
    shift : dict, optional
        name -> truncation shift of ln p.
    blocks : sequence of int
        Sizes of the leading blocks of residuals with a variance of their own
        (:func:`held_statistics`).

    Returns
    -------
    tuple of (str, float, (float, float))
        The monomial, its value and its 95 % interval (SI units of the monomial); empty
        when no parameter is unidentifiable or strongly correlated.
    """
    n, p = jacobian.shape
    if p < 2 or n <= p:
        return ()
    cov, _, _, _ = _covariance(jacobian, residuals, blocks)
    sigma = np.sqrt(np.diag(cov))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(sigma, sigma)
    group = [
        i
        for i in range(p)
        if names[i] in weak or any(abs(corr[i, j]) > 0.9 for j in range(p) if j != i)
    ]
    if len(group) < 2:
        return ()
    _, gsv, gvt = np.linalg.svd(jacobian[:, group], full_matrices=False)
    n_weak = max(1, int(np.count_nonzero(gsv < _RANK_TOL * gsv[0])))
    t = float(stats.t.ppf(0.975, n - p))
    d = np.array([(shift or {}).get(names[i], 0.0) for i in group])
    out = []
    for k in range(len(group) - n_weak):
        text, v = _monomial([names[i] for i in group], gvt[k])
        full = np.zeros(p)
        full[group] = v
        value = float(full @ theta)
        half = t * math.sqrt(max(float(full @ cov @ full), 0.0)) + abs(float(v @ d))
        out.append((text, math.exp(value), (math.exp(value - half), math.exp(value + half))))
    return tuple(out)
