"""The one-term describing function of an odd static law (the paper's eq. 7 method).

For a single odd channel the one-term balance U_1 = N(|Y_1|) Y_1 is solved by a scalar
safeguarded Newton iteration on |Y_1|; for the track loss law N is eq. (7)'s equivalent damping
C_e. :func:`describing_function` interpolates N over the amplitude with a cubic spline in log V
(``scipy.interpolate.CubicSpline``, built once per law and cached).

A law with a :class:`~mountctl.nonlinear.static_law.Similarity`,
law(u) = g phi_1(s u) + q |u| u + l u with a design-independent phi_1, has

.. math::

    N(V) = g s N_1(s V) + \\frac{8 q V}{3 \\pi} + l

so one table of N_1 in log(s V), built once per structure, serves every design (the track's
friction models: phi_1 is the friction loss at D_h = nu = 1, s = (A_c/A_t) D_h / nu).
"""

from __future__ import annotations

import math
import threading
from functools import lru_cache, partial

import numpy as np
from scipy.interpolate import CubicSpline

from .kernels import law_kernel, law_params
from .lure import Channel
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


_V_RANGE = (math.log(1e-9), math.log(1e3))  # log V of a law's own table
_UNIT_RANGE = (math.log(1e-7), math.log(1e11))  # log (s V) of a similarity's unit table


@lru_cache(maxsize=32)
def _describing_table_cached(law_key, odd: bool = False, coarse: bool = False, unit=False):
    """Cubic spline of the describing function against log V over 1e-9..1e3 (a
    :class:`~mountctl.nonlinear.static_law.StaticLaw` evaluated by its compiled kernel).

    ``coarse``: 241 nodes and 64 samples per cycle instead of 1201 and 1024 (about 1e-4 of
    N, a hundredth of the cost), for the initial guesses of the harmonic balance, which set
    where its Newton iteration starts but not where it stops. ``unit``: a similarity's unit
    law over log (s V) in 1e-7..1e11, at half the node spacing (4001 nodes, 401 coarse)."""
    lo, hi = _UNIT_RANGE if unit else _V_RANGE
    nodes = (401 if coarse else 4001) if unit else (241 if coarse else 1201)
    logv = np.linspace(lo, hi, nodes)
    gain = _odd_first_harmonic_gain if odd else first_harmonic_gain
    samples = 64 if coarse else 1024
    law = _rebuild_law(law_key)
    if isinstance(law, StaticLaw):  # the compiled kernel: the same law, a few times faster
        kernel, params = law_kernel(law), law_params(law)
        return CubicSpline(
            logv, gain(lambda u: kernel(u, params, slope=False), np.exp(logv), samples)
        )
    return CubicSpline(logv, gain(law, np.exp(logv), samples))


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
    ev = _evaluator(channel, coarse)
    v = np.asarray(amplitude, dtype=float)
    with np.errstate(divide="ignore"):
        s = np.log(np.maximum(v, 1e-300)).ravel()
    out, _ = ev.value_slope(s)
    out = out.reshape(v.shape)
    big = s.reshape(v.shape) > ev.s_hi
    if np.any(big):
        out = np.where(big, first_harmonic_gain(channel.law, np.where(big, v, 1.0)), out)
    return out


class _Evaluator:
    """N and dN/d log V of one channel's law from its cubic pieces (see the module: a
    similarity's unit table shifted and scaled, or the law's own table).

    Attributes
    ----------
    n0 : float
        N at the small end (V -> 0 within the table).
    s_hi : float
        log V beyond which the table ends (the exact quadrature takes over).
    """

    def __init__(self, channel: Channel, coarse: bool):
        law = channel.law
        sim = law.similarity if isinstance(law, StaticLaw) else None
        odd = bool(channel.odd)
        if sim is None:
            self.pieces = _pieces_cached(_law_key(law), odd, coarse, False)
            self.shift, self.gain, self.quadratic, self.linear = 0.0, 1.0, 0.0, 0.0
            self.s_hi = self.pieces[2]
        else:
            self.pieces = None if sim.unit is None else _pieces_cached(sim.unit, odd, coarse, True)
            self.shift = math.log(sim.scale)
            self.gain = sim.gain * sim.scale
            self.quadratic = 8.0 * sim.quadratic / (3.0 * math.pi)
            self.linear = sim.linear
            self.s_hi = (_UNIT_RANGE[1] if self.pieces else math.inf) - self.shift
        self.n0 = self.linear + (self.gain * self.pieces[0][0, 3] if self.pieces else 0.0)

    def value_slope(self, s):
        """N and dN/ds at s = log V (arrays)."""
        if self.pieces is None:
            n, dn = np.zeros_like(s), np.zeros_like(s)
        elif self.shift == 0.0 and self.gain == 1.0:
            n, dn = _value_slope_log(self.pieces, s)
        else:
            n, dn = _value_slope_log(self.pieces, s + self.shift)
            n *= self.gain
            dn *= self.gain
        if self.quadratic:
            q = self.quadratic * np.exp(s)
            n += q
            dn += q
        if self.linear:
            n += self.linear
        return n, dn


def _evaluator(channel: Channel, coarse: bool = False) -> _Evaluator:
    """The :class:`_Evaluator` of a channel's law (its tables built once, under a lock)."""
    with _TABLE_LOCK:
        return _Evaluator(channel, coarse)


@lru_cache(maxsize=64)
def _pieces_cached(law_key, odd: bool, coarse: bool, unit: bool):
    """The describing table's cubic pieces in one array, for the Newton steps of
    :func:`_solve_one_term` (without the spline's per-call checks).

    Returns ``(tab, s_lo, s_hi, h)``: the table is uniform in s = log V from ``s_lo`` to
    ``s_hi`` in steps ``h``; row i of ``tab`` holds the value coefficients of its interval in
    the local coordinate u = (s - s_i) / h in [0, 1], N = ((d0 u + d1) u + d2) u + d3, and
    those of the slope dN/ds = (e0 u + e1) u + e2.
    """
    spline = _describing_table_cached(law_key, odd, coarse, unit)
    x, c = np.asarray(spline.x), np.asarray(spline.c)
    h = float((x[-1] - x[0]) / (x.size - 1))
    d = c * (h ** np.arange(3, -1, -1.0))[:, None]  # coefficients of u = t / h
    e = np.array([3.0, 2.0, 1.0])[:, None] * d[:3] / h  # of dN/ds in u
    return np.ascontiguousarray(np.vstack([d, e]).T), float(x[0]), float(x[-1]), h


def _value_slope_log(pieces, s):
    """N and dN/ds at s = log V from the pieces (one gather, one Horner pass each); s is
    clipped to the table, the slope is zero outside it."""
    tab, s_lo, s_hi, h = pieces
    sc = np.minimum(np.maximum(s, s_lo), s_hi)
    u = (sc - s_lo) * (1.0 / h)
    i = u.astype(np.intp)
    np.minimum(i, tab.shape[0] - 1, out=i)
    u -= i
    p = np.take(tab, i, axis=0)
    n = ((p[:, 0] * u + p[:, 1]) * u + p[:, 2]) * u + p[:, 3]
    dn = (p[:, 4] * u + p[:, 5]) * u + p[:, 6]
    dn[sc != s] = 0.0
    return n, dn


def _solve_one_term(channel, g_yu, r, tol, max_iter, coarse: bool = False):
    """Solve V |1 - G N(V)| = |R| for V = |Y_1| (vectorized safeguarded Newton in log V).

    With s = log V and a = |1 - G N|^2 = 1 - 2 Re(G) N + |G|^2 N^2 the balance is
    phi(s) = s + log(a) / 2 - log |R| = 0, nearly linear in s for the track's law (N grows
    like V once turbulent), so Newton from the linear small-amplitude guess
    V = |R| / |1 - G N(0)| takes a few steps. The points iterate together until every
    Newton step is below ``tol`` in s (a relative change of V below ``tol``); a bracket
    [lo, hi] of each root (phi(lo) < 0 < phi(hi), V <= |R|) guards the steps: one leaving
    it (uphill or not finite) bisects (in s). The last step, below ``tol``, updates N to
    first order (N + dN/ds ds, exact to ``tol**2``) instead of evaluating the table again.

    Returns
    -------
    y, n, resid : ndarray
        Y_1 = R / (1 - G N), N(V) and the relative residual of the scalar balance
        |V |1 - G N(V)| - |R|| / |R| at the returned V = |Y_1| (0 where R = 0), shaped like
        ``r``; a point that did not converge in ``max_iter`` steps keeps its residual.
    """
    g_yu, r = np.broadcast_arrays(np.asarray(g_yu), np.asarray(r))
    shape = r.shape
    g, rabs = g_yu.reshape(-1), np.abs(r).reshape(-1)
    gr, q = g.real, g.real**2 + g.imag**2
    live = rabs > 0
    all_live = bool(live.all())
    lr = np.log(rabs if all_live else np.where(live, rabs, 1.0))
    ev = _evaluator(channel, coarse)
    beyond = bool(np.any(lr >= ev.s_hi))  # V (<= |R|) may pass the table: exact quadrature
    n0 = ev.n0  # N at the table's small end
    s = lr - 0.5 * np.log(1.0 + n0 * (q * n0 - 2.0 * gr))
    lo, hi = lr - 745.0, lr + 1e-12  # V <= |R|
    converged = False
    for _ in range(max_iter):
        n, dn = ev.value_slope(s)
        if beyond:
            n, dn = _beyond(channel, s, ev.s_hi, n, dn)
        nb = q * n - gr
        a = n * (nb - gr) + 1.0  # |1 - G N|^2
        phi = np.log(a) * 0.5 + s - lr
        step = phi / (dn * nb / a + 1.0)
        np.copyto(lo, s, where=phi < 0)
        np.copyto(hi, s, where=phi > 0)
        s_new = s - step
        bad = ~((s_new >= lo) & (s_new <= hi))
        if bad.any():
            s_new[bad] = 0.5 * (lo[bad] + hi[bad])
            step = s - s_new
        if not all_live:
            step[~live] = 0.0
        s = s_new
        if not (np.abs(step) > tol).any():
            converged = True
            break
    if converged and not beyond:
        n -= dn * step
    else:
        n, dn = ev.value_slope(s)
        if beyond:
            n, _ = _beyond(channel, s, ev.s_hi, n, dn)
    n, g_yu, r = n.reshape(shape), g_yu.reshape(shape), r.reshape(shape)
    m = 1.0 - g_yu * n
    y = r / m if all_live else np.where(live.reshape(shape), r / m, 0.0)
    v, rabs = np.exp(s).reshape(shape), rabs.reshape(shape)
    resid = np.abs(v * np.abs(m) - rabs) / (rabs if all_live else np.where(rabs > 0, rabs, 1.0))
    if not all_live:
        resid[rabs == 0] = 0.0
    return y, n, resid


def _beyond(channel: Channel, s, s_hi, n, dn):
    """N and dN/ds past the table's large end (log V > s_hi) by the exact quadrature (the
    slope by a central difference in s), in place of the table's clipped value and slope."""
    big = s > s_hi
    if np.any(big):
        sb = s[big]
        lo, mid, hi = (first_harmonic_gain(channel.law, np.exp(sb + e)) for e in (-1e-4, 0, 1e-4))
        n[big], dn[big] = mid, (hi - lo) / 2e-4
    return n, dn
