"""The one-term describing function of an odd static law (the paper's eq. 7 method).

For a single odd channel the one-term balance U_1 = N(|Y_1|) Y_1 is solved by a scalar
safeguarded Newton iteration on |Y_1|; for the track loss law N is eq. (7)'s equivalent damping
C_e. :func:`describing_function` interpolates N over the amplitude with a cubic spline in log V
(built once per law and cached).
"""

from __future__ import annotations

import math
import threading
from functools import lru_cache, partial

import numpy as np

from .kernels import law_kernel, law_params
from .lure import Channel
from .spline import CubicSpline
from .static_law import StaticLaw

__all__ = ["describing_function", "first_harmonic_gain"]

_TABLE_LOCK = threading.Lock()


def first_harmonic_gain(law, amplitude, samples: int = 1024):
    """First-harmonic gain of an odd static law, the describing function.

    .. math::

        N(V) = \\frac{1}{\\pi V} \\int_0^{2\\pi} \\mathrm{law}(V \\sin t) \\sin t \\, dt

    Parameters
    ----------
    law : callable
        Odd static law, NumPy-vectorized (output units per input units, e.g. N per m/s).
    amplitude : float or array_like
        Input amplitudes V (units of the law's input), > 0.
    samples : int
        Points of the periodic trapezoid over one cycle.

    Returns
    -------
    ndarray
        N(V), broadcast over ``amplitude`` (law output per unit input: N s/m for a loss force
        of a velocity).

    Examples
    --------
    A linear law has its slope as gain; ``|u| u`` has ``8 V / (3 pi)``:

    >>> import numpy as np
    >>> float(first_harmonic_gain(lambda u: 3.0 * u, 2.0))
    3.0
    >>> g = first_harmonic_gain(lambda u: np.abs(u) * u, 1.5)
    >>> bool(np.isclose(g, 8 * 1.5 / (3 * np.pi)))
    True
    """
    v = np.asarray(amplitude, dtype=float)
    s = np.sin(2 * math.pi * np.arange(samples) / samples)
    return 2.0 * np.mean(law(v[..., None] * s) * s, axis=-1) / v


def _law_key(law):
    if isinstance(law, partial):
        return (law.func, law.args, tuple(sorted(law.keywords.items())))
    return law


def _odd_first_harmonic_gain(law, amplitude, samples: int = 1024):
    """:func:`first_harmonic_gain` of an odd law from a quarter of the samples.

    law(V sin t) sin t is even in sin t for an odd law, so the periodic trapezoid over
    ``samples`` points (a multiple of 4) is twice the sum over a quarter period, the ends
    (sin t = 0 and 1) counted once: the same sum, a quarter of the law evaluations.
    """
    v = np.asarray(amplitude, dtype=float)
    q = samples // 4
    s = np.sin(2 * math.pi * np.arange(q + 1) / samples)
    w = np.full(q + 1, 2.0)
    w[0] = w[-1] = 1.0
    return 2.0 * (2.0 * ((law(v[..., None] * s) * s) @ w) / samples) / v


@lru_cache(maxsize=32)
def _describing_table_cached(law_key, odd: bool = False, coarse: bool = False):
    """Cubic spline of the describing function against log V over 1e-9..1e3 (a
    :class:`~mountctl.nonlinear.static_law.StaticLaw` evaluated by its compiled kernel).

    ``coarse``: 241 nodes and 64 samples per cycle instead of 1201 and 1024 (about 1e-4 of
    N, a hundredth of the cost), for the initial guesses of the harmonic balance, which set
    where its Newton iteration starts but not where it stops."""
    logv = np.linspace(math.log(1e-9), math.log(1e3), 241 if coarse else 1201)
    gain = _odd_first_harmonic_gain if odd else first_harmonic_gain
    samples = 64 if coarse else 1024
    law = _rebuild_law(law_key)
    if isinstance(law, StaticLaw):  # the compiled kernel: the same law, a few times faster
        kernel, params = law_kernel(law), law_params(law)
        return CubicSpline(
            logv, gain(lambda u: kernel(u, params, slope=False), np.exp(logv), samples)
        )
    return CubicSpline(logv, gain(law, np.exp(logv), samples))


def _describing_table(law_key, odd: bool = False, coarse: bool = False):
    """The cached spline of :func:`_describing_table_cached`, built under a lock."""
    with _TABLE_LOCK:
        return _describing_table_cached(law_key, odd, coarse)


def _rebuild_law(key):
    if isinstance(key, tuple) and len(key) == 3 and callable(key[0]):
        return partial(key[0], *key[1], **dict(key[2]))
    return key


def describing_function(channel: Channel, amplitude):
    """First-harmonic gain of an odd static law for an input amplitude ``amplitude``.

    ``N(V) = (1/(pi V)) int law(V sin t) sin t dt``: for the track loss law this is the
    equivalent damping C_e of eq. (7) (N s/m) at chamber-velocity amplitude V (m/s).
    Interpolated from a cubic spline in log V over 1e-9..1e3 (exact quadrature beyond).

    Parameters
    ----------
    channel : Channel
        A channel with an odd static law.
    amplitude : float or array_like
        Input amplitude V, in the units of the channel's output (m/s for the track).

    Returns
    -------
    ndarray
        N(V), law output per unit input (N s/m for the track).
    """
    return _describing(channel, amplitude)


def _describing(channel: Channel, amplitude, coarse: bool = False):
    """:func:`describing_function`, from the coarse table with ``coarse``."""
    spline = _describing_table(_law_key(channel.law), bool(channel.odd), coarse)
    v = np.asarray(amplitude, dtype=float)
    lv = np.log(np.clip(v, 1e-9, 1e3))
    out = spline(lv)
    out = np.where(v <= 1e-9, spline(math.log(1e-9)), out)
    big = v > 1e3
    if np.any(big):
        out = np.where(big, first_harmonic_gain(channel.law, np.where(big, v, 1.0)), out)
    return out


def _df_derivative(channel: Channel, v, coarse: bool = False):
    return _df_value_slope(channel, v, coarse)[1]


def _df_value_slope(channel: Channel, v, coarse: bool = False):
    """N(V) and dN/dV from the spline's pieces (uniform in log V: the piece by arithmetic,
    value and slope in one Horner pass); V clipped to 1e-9..1e3, slope zero outside."""
    spline = _describing_table(_law_key(channel.law), bool(channel.odd), coarse)
    x, c = spline.x, spline.c
    lv = np.log(np.clip(v, 1e-9, 1e3))
    h = (x[-1] - x[0]) / (x.size - 1)
    i = np.clip(((lv - x[0]) / h).astype(np.intp), 0, x.size - 2)
    t = lv - x[i]
    c0, c1, c2, c3 = c[0, i], c[1, i], c[2, i], c[3, i]
    val = ((c0 * t + c1) * t + c2) * t + c3
    dval = (3.0 * c0 * t + 2.0 * c1) * t + c2
    inside = (v > 1e-9) & (v < 1e3)
    return val, np.where(inside, dval / np.maximum(v, 1e-300), 0.0)


def _solve_one_term(channel, g_yu, r, tol, max_iter, coarse: bool = False):
    """Solve V |1 - G N(V)| = |R| for V = |Y_1| (vectorized safeguarded Newton).

    Each point iterates until its step is below ``tol |R|`` and then stays fixed (the
    bracket [lo, hi] of the root guards the Newton steps; a step leaving it bisects).
    """
    g_yu, r = np.broadcast_arrays(np.asarray(g_yu), np.asarray(r))
    shape = r.shape
    g_all, r_all = g_yu.reshape(-1), r.reshape(-1)
    rabs_all = np.abs(r_all)
    big = rabs_all >= 1e3  # V (<= |R|) may pass 1e3: the exact quadrature beyond
    v_all = rabs_all / np.abs(1.0 - g_all * _describing(channel, 1e-9, coarse))
    lo_all, hi_all = np.zeros_like(rabs_all), rabs_all * (1 + 1e-12) + 1e-300  # V <= |R|
    act = np.flatnonzero(rabs_all > 0)
    for _ in range(max_iter):
        if act.size == 0:
            break
        v, g, rabs, lo, hi = v_all[act], g_all[act], rabs_all[act], lo_all[act], hi_all[act]
        if np.any(big[act]):
            n, dn = _describing(channel, v, coarse), _df_derivative(channel, v, coarse)
        else:
            n, dn = _df_value_slope(channel, v, coarse)
        m = 1.0 - g * n
        am = np.abs(m)
        phi = v * am - rabs
        lo = np.where(phi < 0, v, lo)
        hi = np.where(phi > 0, v, hi)
        dphi = am + v * np.real(np.conj(m) * (-g * dn)) / np.maximum(am, 1e-300)
        step = np.where(dphi > 0, phi / np.where(dphi > 0, dphi, 1.0), 0.0)
        v_new = v - step
        bad = ((v_new < lo) | (v_new > hi) | ~np.isfinite(v_new)) & (phi != 0)
        v_new = np.where(bad, 0.5 * (lo + hi), v_new)
        v_all[act], lo_all[act], hi_all[act] = v_new, lo, hi
        act = act[np.abs(v_new - v) > tol * np.maximum(rabs, 1e-300)]
    v_all = v_all.reshape(shape)
    n = _describing(channel, v_all, coarse)
    y = r / (1.0 - g_yu * n)
    rabs = np.abs(r)
    # the scalar balance at the returned V (|Y| |1 - G N(|Y|)| = |R| with |Y| = V)
    resid = np.abs(v_all * np.abs(1 - g_yu * n) - rabs) / np.maximum(rabs, 1e-300)
    resid = np.where(rabs == 0, 0.0, resid)
    return y, n, resid
